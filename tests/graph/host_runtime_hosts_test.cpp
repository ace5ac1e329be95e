// The host runtime among hosts, in one process on loopback: clock offsets to the master
// measured from heartbeats and warned about past the graph's limit, joining a run (its origin,
// a second process of one host refused), host-local topics read outside the graph, and a
// contract-only component refused by name.
#include "tests/graph/host_runtime_fixture.hpp"

#include <gtest/gtest.h>

namespace ptg::runtime {
namespace {

using namespace test_support;  // NOLINT(google-build-using-namespace): the fixture's parts

// Client c sends probes to master m.
constexpr const char* kProbes = R"(
  source: { type: util.probe_source, host: c, params: { rate_hz: 50 }, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
)";

// Heartbeats every 50 ms: a clock offset estimate forms within a second.
HostOptions fast_heartbeats(HostOptions o) {
  o.heartbeat_period = std::chrono::milliseconds(50);
  return o;
}

TEST_F(HostRuntimeTest, AHostMeasuresItsClockOffsetToTheMasterFromHeartbeats) {
  const auto c = load("[m, c]", kProbes);
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  auto mo = fast_heartbeats(options("m"));
  auto co = fast_heartbeats(options("c"));
  // c's clock runs 300 ms ahead: far enough past 33 ms that the warning stands even when a
  // loaded machine (sanitizers) makes the exchanges' delay, the estimate's uncertainty, large.
  co.wall_clock = [] { return wall_now_ns() + 300'000'000; };
  HostRuntime master(c.graph, mo);
  HostRuntime client(c.graph, co);
  EXPECT_EQ(client.master(), "m");
  master.start();
  client.start();
  ASSERT_TRUE(eventually([&] { return std::fabs(client.status().clock_offset_ms() - 300) < 5; }))
      << client.status().clock_offset_ms();
  EXPECT_EQ(master.status().clock_offset_ms(), 0);
  // The master's table shows the client's offset from the client's own status, flagged.
  ASSERT_TRUE(eventually([&] {
    return format_status_table(master.hosts(), wall_now_ns()).find("(over 33 ms!)") !=
           std::string::npos;
  }));
  // The client says so in its log, once, with the graph's limit.
  ASSERT_TRUE(eventually([&] {
    return log().find("c: clock offset to the master +") != std::string::npos;
  })) << log();
  const auto said = log();
  EXPECT_NE(said.find("ms, above the graph's 33 ms (lan.max_clock_offset_ms)"), std::string::npos)
      << said;
  client.stop();
  master.stop();
  EXPECT_EQ(occurrences(log(), "above the graph's"), 1U) << log();
}

TEST_F(HostRuntimeTest, AClockOffsetWithinTheGraphsLimitIsNotWarnedAbout) {
  const auto c = load("[m, c]\nlan: { max_clock_offset_ms: 150 }", kProbes);
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  EXPECT_EQ(c.graph.max_clock_offset_ms, 150);
  auto mo = fast_heartbeats(options("m"));
  auto co = fast_heartbeats(options("c"));
  co.wall_clock = [] { return wall_now_ns() + 80'000'000; };
  HostRuntime master(c.graph, mo);
  HostRuntime client(c.graph, co);
  master.start();
  client.start();
  ASSERT_TRUE(eventually([&] { return std::fabs(client.status().clock_offset_ms() - 80) < 5; }));
  client.stop();
  master.stop();
  EXPECT_EQ(log().find("clock offset to the master"), std::string::npos) << log();
}

// A host joins the run: it takes the run's origin from the master's heartbeats (a client
// started late sees the scenario where the master is), a second process for a host that runs
// is refused by name, a host on another kind of clock is refused. Should two processes run for
// one host anyway (started at the same moment), the master reports two claimants, once.
TEST_F(HostRuntimeTest, AHostJoinsTheRunsOriginAndASecondProcessOfAHostIsRefused) {
  const auto c = load("[m, c, d]", R"(
  source: { type: util.probe_source, host: c, params: { rate_hz: 20 }, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
  other: { type: util.probe_source, host: d, params: { rate_hz: 1 }, outputs: { probes: q } }
  other_sink: { type: util.probe_sink, host: m, inputs: { probes: q } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  const std::int64_t origin = wall_now_ns() - 5'000'000'000;  // the run began 5 s ago
  auto mo = options("m");
  mo.clock = GraphClock::wall(origin);
  HostRuntime master(c.graph, mo);
  master.start();

  auto co = options("c");
  co.join_window = std::chrono::milliseconds(5000);
  co.adopt_origin = true;
  HostRuntime client(c.graph, co);
  client.start();
  EXPECT_NE(log().find("c: started 1 component(s) on"), std::string::npos) << log();
  EXPECT_NE(log().find("origin " + std::to_string(origin) + " (the run's, from m)"),
            std::string::npos)
      << log();

  auto again = options("c");
  again.join_window = std::chrono::milliseconds(5000);
  try {
    HostRuntime second(c.graph, again);
    ADD_FAILURE() << "a second process of host c started";
  } catch (const RuntimeError& e) {
    EXPECT_EQ(std::string(e.what()).find("host c is already running: pid " +
                                         std::to_string(getpid()) + " on "),
              0U)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(" since "), std::string::npos) << e.what();
  }

  auto simulated = options("d");
  simulated.join_window = std::chrono::milliseconds(5000);
  simulated.clock = GraphClock::simulated(2, wall_now_ns());
  try {
    HostRuntime d(c.graph, simulated);
    ADD_FAILURE() << "a host on a simulated clock joined a wall-clock run";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("runs wall time, this host simulated time at 2x"),
              std::string::npos)
        << e.what();
  }

  // Started without listening (as two processes started at once would): both run.
  auto racing = options("c");
  HostRuntime twin(c.graph, racing);
  twin.start();
  ASSERT_TRUE(eventually([&] {
    return log().find("m: host c claimed by two processes: pid ") != std::string::npos;
  })) << log();
  std::this_thread::sleep_for(std::chrono::seconds(1));  // heartbeats go on alternating
  const auto text = log();
  EXPECT_LE(occurrences(text, "m: host c restarted"), 1U) << text;
  // The twin started later: it is told to give way; the first goes on.
  ASSERT_TRUE(eventually([&] { return twin.displaced().has_value(); })) << log();
  EXPECT_EQ(twin.displaced()->find("host c is also run by an older process: pid "), 0U)
      << *twin.displaced();
  EXPECT_FALSE(client.displaced().has_value());
  EXPECT_NE(log().find("another process also runs host c: pid "), std::string::npos) << log();
  twin.stop();
  ASSERT_TRUE(eventually([&] {
    return log().find("m: host c claimed by one process again") != std::string::npos;
  })) << log();
  client.stop();
  master.stop();
}

TEST_F(HostRuntimeTest, AHeavyTopicReadOutsideTheGraphStaysOnAHostLocalTopic) {
  const auto c = load("[h]", R"(
  camera: { type: util.image_source, host: h, params: { fps: 50 },
            outputs: { image: { topic: cam/image, external: true } } }
  check: { type: util.image_check, host: h, inputs: { image: cam/image },
           outputs: { frames: frames } }
  sink: { type: util.probe_sink, host: h, inputs: { probes: frames } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  HostRuntime host(c.graph, options("h"));
  // A program outside the graph on the same host: shared memory only, the host-local name.
  auto config = dds::loopback_config(static_cast<std::uint32_t>(c.graph.domain), "outside");
  config.reach = dds::Reach::kHost;
  dds::Participant outside(config);
  std::atomic<int> intact{0};
  auto reader = outside.make_reader<msg::ImageRgb8FullHd>(
      "ptg/runtime_test/h/cam/image", {.reliable = false, .depth = 2, .transient_local = false},
      [&](const msg::ImageRgb8FullHd& image, const dds::SampleMeta&) {
        if (image.width() == 1920 && image.height() == 1080) intact.fetch_add(1);
      });
  // The graph-wide name, which a LAN participant would use: must stay silent.
  std::atomic<int> leaked{0};
  auto wide = outside.make_reader<msg::ImageRgb8FullHd>(
      "ptg/runtime_test/cam/image", {.reliable = false, .depth = 2, .transient_local = false},
      [&](const msg::ImageRgb8FullHd&, const dds::SampleMeta&) { leaked.fetch_add(1); });
  host.start();
  EXPECT_TRUE(eventually([&] { return intact.load() >= 5; })) << intact.load();
  host.stop();
  EXPECT_EQ(leaked.load(), 0);
}

TEST_F(HostRuntimeTest, RefusesAContractOnlyComponentByName) {
  component::Registry r = test_registry(obs_);
  r.add(Contract("test.contract_only", "no algorithm yet")
            .output("out", "Probe", traffic::fixed(200, 1), "")
            .not_runnable("not built yet (planned)"));
  registry_ = std::move(r);
  const auto c = load("[h]", "  x: { type: test.contract_only, host: h, outputs: { out: o } }\n");
  try {
    HostRuntime host(c.graph, options("h"));
    FAIL();
  } catch (const RuntimeError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot run components.x (test.contract_only): not built yet (planned)");
  }
}

}  // namespace
}  // namespace ptg::runtime
