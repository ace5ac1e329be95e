// The host runtime in one process: in-process delivery without copies, strand exclusivity,
// drop counting on a slow reader, isolation and restart of a failing component, stop flushing
// sinks and going in dataflow order, simulated clocks, transforms, and the refusal of a heavy
// type that would leave its host.
#include "tests/graph/host_runtime_fixture.hpp"

#include <gtest/gtest.h>

namespace ptg::runtime {
namespace {

using namespace test_support;  // NOLINT(google-build-using-namespace): the fixture's parts

TEST_F(HostRuntimeTest, DeliversInProcessInOrderAndSharesOneMessageAmongReaders) {
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, params: { rate_hz: 2000, count: 200 },
            outputs: { probes: p } }
  recorder: { type: test.recorder, host: h,
              inputs: { a: { topic: p, depth: 500 }, b: { topic: p, depth: 500 } } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("h"));
  host.start();
  ASSERT_TRUE(eventually([this] { return received() >= 400; })) << received();
  host.stop();
  const std::lock_guard lock(obs_.mutex);
  const auto& o = obs_;
  ASSERT_EQ(o.indices.size(), 400U);
  // Each message reaches both inputs as the same object; per input, indices are in order.
  std::map<std::uint64_t, std::set<const void*>> objects;
  for (std::size_t i = 0; i < o.indices.size(); ++i) objects[o.indices[i]].insert(o.addresses[i]);
  ASSERT_EQ(objects.size(), 200U);
  for (const auto& [index, addresses] : objects) EXPECT_EQ(addresses.size(), 1U) << index;
  EXPECT_EQ(o.overlaps.load(), 0);
  EXPECT_EQ(o.stops.load(), 1);
}

// Two sources at 3 kHz into one recorder with a 1 ms timer, on 4 threads (more than the cores):
// overlapping callbacks would show. `recorder` is test.recorder (pool) or test.inline_recorder
// (its callbacks may also run on the DDS/timer threads).
TEST_F(HostRuntimeTest, NeverRunsTwoCallbacksOfOneComponentAtOnce) {
  EXPECT_EQ(overlaps_with("test.recorder"), 0);
}

TEST_F(HostRuntimeTest, InlineCallbacksStillNeverOverlap) {
  EXPECT_EQ(overlaps_with("test.inline_recorder"), 0);
}

// An inline source ticks on the timer thread. An inline reader of its topic is handed each probe
// on that same thread, with no hand-over to the pool; a pool reader never is.
TEST_F(HostRuntimeTest, InlineInputHandlersRunOnTheDeliveringThread) {
  const auto on_tick_thread = [this](const std::string& reader) {
    {
      const std::lock_guard lock(obs_.mutex);
      obs_.tick_threads.clear();
      obs_.handler_threads.clear();
    }
    const auto c = load("[h]", R"(
  source: { type: test.inline_thread_source, host: h, outputs: { probes: p } }
  reader: { type: )" + reader + R"(, host: h, inputs: { in: { topic: p, depth: 100 } } }
)");
    EXPECT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
    HostRuntime host(c.graph, options("h"));
    host.start();
    EXPECT_TRUE(eventually([this] {
      const std::lock_guard lock(obs_.mutex);
      return obs_.handler_threads.size() >= 50;
    }));
    host.stop();
    const std::lock_guard lock(obs_.mutex);
    const std::set<std::thread::id> tick(obs_.tick_threads.begin(), obs_.tick_threads.end());
    EXPECT_EQ(tick.size(), 1U) << "one timer thread";
    return std::count_if(obs_.handler_threads.begin(), obs_.handler_threads.end(),
                         [&](std::thread::id t) { return tick.contains(t); });
  };
  EXPECT_GE(on_tick_thread("test.inline_thread_reader"), 50);
  EXPECT_EQ(on_tick_thread("test.thread_reader"), 0);
}

TEST_F(HostRuntimeTest, AnInlineComponentThatTakesLongIsNamed) {
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, params: { rate_hz: 50, count: 3 },
            outputs: { probes: p } }
  slow: { type: test.inline_recorder, host: h, params: { delay_ms: 20 }, inputs: { a: p } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("h"));
  host.start();
  ASSERT_TRUE(eventually([this] { return received() == 3; }));
  host.stop();
  const auto text = log();
  EXPECT_NE(text.find("component slow (test.inline_recorder) declares inline callbacks but one "
                      "took"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("declares inline"), text.rfind("declares inline")) << "said once";
}

TEST_F(HostRuntimeTest, ASlowReaderDropsItsOldestInputsAndCountsThem) {
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, params: { rate_hz: 1000, count: 300 },
            outputs: { probes: p } }
  recorder: { type: test.recorder, host: h, params: { delay_ms: 10 },
              inputs: { a: { topic: p, depth: 4 } } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("h"));
  host.start();
  ASSERT_TRUE(eventually([&] {
    const auto s = host.status();
    const auto* r = find(s, "recorder");
    return r != nullptr && r->ports()[0].messages() == 300;
  }));
  host.stop();
  const auto s = host.status();
  const auto& port = find(s, "recorder")->ports()[0];
  const std::size_t handled = received();
  EXPECT_GT(port.drops(), 0U);
  // Every message was either handled or dropped, nothing lost silently.
  EXPECT_EQ(handled + port.drops(), 300U) << "handled " << handled << " drops " << port.drops();
  // The newest message always survives a drop-oldest queue.
  const std::lock_guard lock(obs_.mutex);
  EXPECT_EQ(obs_.indices.back(), 299U);
}

TEST_F(HostRuntimeTest, AFailingComponentIsIsolatedAndRestartedOnFailure) {
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, params: { rate_hz: 500 }, outputs: { probes: p } }
  thrower: { type: test.thrower, host: h, restart: on-failure, params: { fail_at: 5 },
             inputs: { in: p }, outputs: { out: q } }
  recorder: { type: test.recorder, host: h, inputs: { a: q } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("h"));
  host.start();
  ASSERT_TRUE(eventually([&] {
    const auto s = host.status();
    return find(s, "thrower")->restarts() >= 1 &&
           find(s, "thrower")->state() == msg::COMPONENT_RUNNING && received() > 20;
  }));
  host.stop();
  const auto s = host.status();
  const auto* t = find(s, "thrower");
  EXPECT_EQ(t->errors(), 1U);
  EXPECT_NE(std::string(t->last_error()).find("probe 5 is poison"), std::string::npos);
  EXPECT_NE(log().find("component thrower (test.thrower) failed: probe 5 is poison"),
            std::string::npos)
      << log();
  EXPECT_NE(log().find("component thrower restarted"), std::string::npos) << log();
  // The others never stopped: the recorder saw probes before and after the failure.
  const std::lock_guard lock(obs_.mutex);
  EXPECT_EQ(obs_.indices.front(), 0U);
  EXPECT_GT(obs_.indices.back(), 5U);
}

TEST_F(HostRuntimeTest, ANeverRestartedComponentStaysFailedWhileTheHostRuns) {
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, params: { rate_hz: 500 }, outputs: { probes: p } }
  thrower: { type: test.thrower, host: h, params: { fail_at: 2 }, inputs: { in: p },
             outputs: { out: q } }
  recorder: { type: test.recorder, host: h, inputs: { a: p, b: q } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("h"));
  host.start();
  ASSERT_TRUE(eventually([this] { return received() > 50; }));
  const auto s = host.status();
  EXPECT_EQ(find(s, "thrower")->state(), msg::COMPONENT_FAILED);
  EXPECT_EQ(find(s, "thrower")->restarts(), 0U);
  EXPECT_EQ(find(s, "recorder")->state(), msg::COMPONENT_RUNNING);
  // Inputs that arrive while failed are counted as drops of the failed component.
  ASSERT_TRUE(eventually([&] { return find(host.status(), "thrower")->ports()[0].drops() > 0; }));
  host.stop();
}

TEST_F(HostRuntimeTest, AHandlerOfTheWrongTypeFailsThatComponentAtStart) {
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, outputs: { probes: p } }
  wrong: { type: test.wrong_type, host: h, inputs: { in: p } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("h"));
  host.start();
  const auto s = host.status();
  EXPECT_EQ(find(s, "wrong")->state(), msg::COMPONENT_FAILED);
  EXPECT_NE(std::string(find(s, "wrong")->last_error())
                .find("input 'in' carries Probe, the handler takes Heartbeat"),
            std::string::npos)
      << find(s, "wrong")->last_error();
  EXPECT_EQ(find(s, "source")->state(), msg::COMPONENT_RUNNING);
  host.stop();
}

TEST_F(HostRuntimeTest, StopFlushesSinks) {
  const auto report = dir_ / "report.yaml";
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, params: { rate_hz: 1000, count: 50 },
            outputs: { probes: p } }
  sink: { type: util.probe_sink, host: h, params: { report: ")" +
                                 report.string() + R"(" }, inputs: { probes: p } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  {
    HostRuntime host(c.graph, options("h"));
    host.start();
    ASSERT_TRUE(
        eventually([&] { return find(host.status(), "sink")->ports()[0].messages() == 50; }));
    EXPECT_FALSE(fs::exists(report));
  }  // the destructor stops
  std::ifstream in(report);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("received: 50\n"), std::string::npos) << text;
  EXPECT_NE(text.find("complete_in_order: true"), std::string::npos) << text;
}

TEST_F(HostRuntimeTest, SimulatedClockRunsSourcesFasterWithConsistentStamps) {
  const auto c = load("[h]", R"(
  source: { type: util.probe_source, host: h, params: { rate_hz: 100, count: 100 },
            outputs: { probes: p } }
  recorder: { type: test.recorder, host: h, inputs: { a: { topic: p, depth: 200 } } }
)");
  // A queue deep enough that a recorder slowed down (ASan) drops nothing: this is about stamps.
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  auto o = options("h");
  o.clock = GraphClock::simulated(20, wall_now_ns());
  HostRuntime host(c.graph, o);
  const auto t0 = std::chrono::steady_clock::now();
  host.start();
  // 100 probes at 100 Hz is 1 s of graph time: about 50 ms of wall time at 20x.
  ASSERT_TRUE(eventually([this] { return received() == 100; }));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  host.stop();
  // In real time 100 ticks of 10 ms take 0.99 s.
  EXPECT_LT(wall_s, 0.99) << "100 ticks of 10 ms at 20x took " << wall_s << " s";
  // The stamps are the ticks' graph times: on the 10 ms grid and increasing, however late the
  // machine ran each tick (a tick it could not keep up with is skipped, not stamped late).
  const std::lock_guard lock(obs_.mutex);
  const auto& t = obs_.stamps;
  ASSERT_EQ(t.size(), 100U);
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_GT(t[i], t[i - 1]);
    EXPECT_EQ((t[i] - t[0]) % 10'000'000, 0) << i;
  }
}

TEST_F(HostRuntimeTest, RefusesAHeavyTypeThatWouldLeaveItsHostEvenWithoutValidation) {
  const auto c = load("[a, b]", R"(
  camera: { type: util.image_source, host: a, outputs: { image: cam/image } }
  check: { type: util.image_check, host: b, inputs: { image: cam/image },
           outputs: { frames: frames } }
  sink: { type: util.probe_sink, host: b, inputs: { probes: frames } }
)");
  // The validator says so first ...
  ASSERT_TRUE(c.diagnostics.has_errors());
  EXPECT_NE(c.diagnostics.format().find("cam/image"), std::string::npos);
  // ... and the runtime refuses by construction when validation is skipped.
  try {
    HostRuntime host(c.graph, options("a"));
    FAIL() << "the writer of a forbidden type was created on a LAN participant";
  } catch (const RuntimeError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("topic 'cam/image' (ImageRgb8FullHd) from host a to b"), std::string::npos)
        << what;
    EXPECT_NE(what.find("may not leave its host"), std::string::npos) << what;
  }
  try {
    HostRuntime host(c.graph, options("b"));
    FAIL() << "the reader of a forbidden type was created on a LAN participant";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("topic 'cam/image' (ImageRgb8FullHd) from a to host b"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(HostRuntimeTest, TransformsFromCalibrationAndTopicsInterpolatedAtTheStamp) {
  const auto calibration = dir_ / "rig.yaml";
  std::ofstream(calibration) << "transforms:\n  - { parent: world, child: rig, translation: [0, 0, "
                                "2], rotation: [0, 0, 0, 1] }\n";
  const auto c = load("[h]\nframes: { calibration: " + calibration.string() + ", topics: tf }", R"(
  tf: { type: test.tf_source, host: h, outputs: { tf: tf } }
  source: { type: util.probe_source, host: h, params: { rate_hz: 50 }, outputs: { probes: p } }
  user: { type: test.frame_user, host: h, inputs: { in: p } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  ASSERT_EQ(c.graph.static_transforms.size(), 1U);
  HostRuntime host(c.graph, options("h"));
  host.start();
  ASSERT_TRUE(eventually([this] {
    const std::lock_guard lock(obs_.mutex);
    return obs_.lookups.size() >= 10;
  }));
  host.stop();
  const std::lock_guard lock(obs_.mutex);
  for (const auto& [stamp_s, t] : obs_.lookups) {
    EXPECT_NEAR(t.x(), stamp_s, 1e-5) << "the moving edge interpolated at the lookup's stamp";
    EXPECT_NEAR(t.z(), 2.0, 1e-12) << "the static edge from the calibration file";
  }
  // Lookups before the camera's first transforms fail with a message, never a crash.
  for (const auto& e : obs_.lookup_errors) EXPECT_NE(e.find("camera"), std::string::npos) << e;
}

// A stop goes writers first: what a component emits as it stops passes a relay that still
// runs and reaches the recorder, as a counter's last crossings reach sink.record.
TEST_F(HostRuntimeTest, WhatAComponentEmitsAsItStopsReachesItsReadersDownstream) {
  const auto c = load("[m]", R"(
  rec: { type: test.recorder, host: m, inputs: { a: relayed } }
  relay: { type: util.relay, host: m, inputs: { in: last }, outputs: { out: relayed } }
  last: { type: test.last_word, host: m, outputs: { probes: last } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("m"));
  host.start();
  ASSERT_TRUE(eventually([&] {
    const auto s = host.status();
    return std::all_of(s.components().begin(), s.components().end(),
                       [](const auto& comp) { return comp.state() == msg::COMPONENT_RUNNING; });
  }));
  host.stop();
  const std::lock_guard lock(obs_.mutex);
  EXPECT_EQ(obs_.indices, (std::vector<std::uint64_t>{1000, 1001, 1002})) << log();
}

}  // namespace
}  // namespace ptg::runtime
