// The host runtime in one process: in-process delivery without copies, strand exclusivity,
// drop counting on a slow reader, isolation and restart of a failing component, stop flushing
// sinks, and the refusal of a heavy type that would leave its host.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/dds/participant.hpp"
#include "graph/runtime/host_runtime.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/system.h"

namespace ptg::runtime {
namespace {

namespace fs = std::filesystem;
using component::Component;
using component::Context;
using component::Contract;
using component::Setup;
using component::Shared;
namespace traffic = component::traffic;

// What the test components saw; each test's registry hands its own to the factories.
struct Observations {
  std::mutex mutex;
  std::vector<std::uint64_t> indices;
  std::vector<const void*> addresses;  // of the messages received, to prove sharing
  std::vector<std::int64_t> stamps;
  std::vector<std::pair<double, Eigen::Vector3d>>
      lookups;  // stamp in s, world_T_camera translation
  std::vector<std::string> lookup_errors;
  std::atomic<int> in_callback{0};
  std::atomic<int> overlaps{0};
  std::atomic<int> stops{0};
  std::atomic<int> constructed{0};
  std::vector<std::thread::id> tick_threads;     // of test.thread_source
  std::vector<std::thread::id> handler_threads;  // of test.thread_reader
};
void enter(Observations& o) {
  if (o.in_callback.fetch_add(1) != 0) o.overlaps.fetch_add(1);
}
void leave(Observations& o) {
  o.in_callback.fetch_sub(1);
}

// Reads two inputs and ticks, and records whether two callbacks ever overlapped.
class Recorder final : public Component {
 public:
  Recorder(Setup& setup, Observations& o) : o_(o), delay_ms_(setup.params().integer("delay_ms")) {
    o_.constructed.fetch_add(1);
    const auto handle = [this](const Shared<msg::Probe>& p, Context&) {
      enter(o_);
      {
        const std::lock_guard lock(o_.mutex);
        o_.indices.push_back(p->index());
        o_.addresses.push_back(p.get());
        o_.stamps.push_back(p->header().stamp_ns());
      }
      if (delay_ms_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms_));
      leave(o_);
    };
    setup.on<msg::Probe>("a", handle);
    setup.on<msg::Probe>("b", handle);
    setup.every(std::chrono::milliseconds(1), [this](component::TimeNs, Context&) {
      enter(o_);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      leave(o_);
    });
  }
  void stop(Context&) override { o_.stops.fetch_add(1); }

 private:
  Observations& o_;
  std::int64_t delay_ms_;
};

// Throws on the message whose index is `fail_at`.
class Thrower final : public Component {
 public:
  Thrower(Setup& setup, Observations& o)
      : fail_at_(static_cast<std::uint64_t>(setup.params().integer("fail_at"))) {
    o.constructed.fetch_add(1);
    setup.on<msg::Probe>("in", [this](const msg::Probe& p, Context& ctx) {
      if (p.index() == fail_at_)
        throw std::runtime_error("probe " + std::to_string(fail_at_) + " is poison");
      ctx.emit("out", p);
    });
  }

 private:
  std::uint64_t fail_at_;
};

// Declares a handler of the wrong type: a programming error caught at start.
class WrongType final : public Component {
 public:
  explicit WrongType(Setup& setup) {
    setup.on<msg::Heartbeat>("in", [](const msg::Heartbeat&, Context&) {});
  }
};

// Says its last word as it stops: probes 1000, 1001, 1002 (as a counter sends the crossings
// its stop completes).
class LastWord final : public Component {
 public:
  explicit LastWord(Setup&) {}
  void stop(Context& ctx) override {
    for (std::uint64_t i = 1000; i < 1003; ++i) {
      msg::Probe p;
      p.index(i);
      p.header().stamp_ns(ctx.now_ns());
      ctx.emit("probes", std::move(p));
    }
  }
};

// Records the thread of each tick, then emits a probe from it.
class ThreadSource final : public Component {
 public:
  ThreadSource(Setup& setup, Observations& o) {
    setup.every(std::chrono::milliseconds(2),
                [&o, index = std::uint64_t{0}](component::TimeNs at, Context& ctx) mutable {
                  {
                    const std::lock_guard lock(o.mutex);
                    o.tick_threads.push_back(std::this_thread::get_id());
                  }
                  msg::Probe p;
                  p.index(index++);
                  p.header().stamp_ns(at);
                  ctx.emit("probes", std::move(p));
                });
  }
};

// Records the thread each probe is handled on.
class ThreadReader final : public Component {
 public:
  ThreadReader(Setup& setup, Observations& o) {
    setup.on<msg::Probe>("in", [&o](const msg::Probe&, Context&) {
      const std::lock_guard lock(o.mutex);
      o.handler_threads.push_back(std::this_thread::get_id());
    });
  }
};

// Emits rig -> camera with x = its stamp in seconds, so that an interpolated lookup is checkable.
class TfSource final : public Component {
 public:
  explicit TfSource(Setup& setup) {
    setup.every(std::chrono::milliseconds(10), [](component::TimeNs at, Context& ctx) {
      msg::Transform t;
      t.header().stamp_ns(at);
      msgs::set_frame_id(t, "rig");
      t.child_frame_id("camera");
      t.translation().x(static_cast<double>(at) * 1e-9);
      t.rotation().w(1);
      ctx.emit("tf", std::move(t));
    });
  }
};

// Looks up world -> camera 100 ms before each probe's stamp.
class FrameUser final : public Component {
 public:
  FrameUser(Setup& setup, Observations& o) {
    setup.on<msg::Probe>("in", [&o](const msg::Probe& p, Context& ctx) {
      const auto stamp = p.header().stamp_ns() - 100'000'000;
      const auto r = ctx.transform("world", "camera", stamp);
      const std::lock_guard lock(o.mutex);
      if (const auto* pose = std::get_if<Eigen::Isometry3d>(&r)) {
        o.lookups.push_back({static_cast<double>(stamp) * 1e-9, pose->translation()});
      } else {
        o.lookup_errors.push_back(std::get<component::TransformError>(r).message);
      }
    });
  }
};

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

component::Registry test_registry(Observations& o) {
  component::Registry r;
  for (const auto& c : component::builtin_registry().contracts()) {
    if (c.type().starts_with("util.")) r.add(c);
  }
  r.add(Contract("test.recorder", "records probes from two inputs")
            .input("a", "Probe", "")
            .optional_input("b", "Probe", "")
            .param("delay_ms", std::int64_t{0}, "ms", {0, 1000}, "time spent per message")
            .implementation([&o](Setup& s) -> std::unique_ptr<Component> {
              return std::make_unique<Recorder>(s, o);
            }));
  // The same, run inline: input handlers on the delivering thread, ticks on the timer thread.
  r.add(Contract("test.inline_recorder", "records probes from two inputs, inline")
            .input("a", "Probe", "")
            .optional_input("b", "Probe", "")
            .param("delay_ms", std::int64_t{0}, "ms", {0, 1000}, "time spent per message")
            .inline_handlers()
            .implementation([&o](Setup& s) -> std::unique_ptr<Component> {
              return std::make_unique<Recorder>(s, o);
            }));
  for (const bool run_inline : {false, true}) {
    auto source = Contract(run_inline ? "test.inline_thread_source" : "test.thread_source",
                           "ticks every 2 ms, records the tick's thread, emits a probe")
                      .output("probes", "Probe", traffic::fixed(200, 500), "");
    auto reader = Contract(run_inline ? "test.inline_thread_reader" : "test.thread_reader",
                           "records the thread of each probe it handles")
                      .input("in", "Probe", "");
    if (run_inline) {
      source.inline_handlers();
      reader.inline_handlers();
    }
    r.add(source.implementation([&o](Setup& s) -> std::unique_ptr<Component> {
      return std::make_unique<ThreadSource>(s, o);
    }));
    r.add(reader.implementation([&o](Setup& s) -> std::unique_ptr<Component> {
      return std::make_unique<ThreadReader>(s, o);
    }));
  }
  r.add(Contract("test.thrower", "forwards probes, throws on one")
            .input("in", "Probe", "")
            .output("out", "Probe", traffic::per_input_message(200, "in"), "")
            .param("fail_at", std::int64_t{3}, "", {0, 1e9}, "index that throws")
            .implementation([&o](Setup& s) -> std::unique_ptr<Component> {
              return std::make_unique<Thrower>(s, o);
            }));
  r.add(Contract("test.tf_source", "a moving camera")
            .output("tf", "Transform", traffic::fixed(300, 100), "")
            .implementation<TfSource>());
  r.add(Contract("test.frame_user", "looks up transforms")
            .input("in", "Probe", "")
            .implementation([&o](Setup& s) -> std::unique_ptr<Component> {
              return std::make_unique<FrameUser>(s, o);
            }));
  r.add(Contract("test.last_word", "emits three probes as it stops")
            .output("probes", "Probe", traffic::fixed(200, 1), "")
            .implementation<LastWord>());
  r.add(Contract("test.wrong_type", "handler of the wrong type")
            .input("in", "Probe", "")
            .implementation<WrongType>());
  return r;
}

class HostRuntimeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_host_runtime_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A graph file from the components part; domain unique to this process.
  graph::CheckedGraph load(const std::string& hosts, const std::string& components) {
    const auto file = dir_ / "graph.yaml";
    std::ofstream(file) << "graph: runtime_test\ndds: { domain: " << 150 + getpid() % 80
                        << " }\nhosts: " << hosts << "\ncomponents:\n"
                        << components;
    return graph::check_graph_file(file, registry_);
  }

  HostOptions options(const std::string& host) {
    HostOptions o;
    o.host = host;
    o.participant = dds::loopback_config(0, "test");
    o.restart_backoff = std::chrono::milliseconds(50);
    o.join_window = std::chrono::milliseconds(0);  // the join has its own tests
    o.log = [this](const std::string& line) {
      const std::lock_guard lock(log_mutex_);
      log_ += line + "\n";
    };
    return o;
  }

  std::string log() {
    const std::lock_guard lock(log_mutex_);
    return log_;
  }

  template <class P>
  static bool eventually(P predicate,
                         std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (predicate()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return predicate();
  }

  const msg::ComponentStatus* find(const msg::HostStatus& s, const std::string& name) {
    for (const auto& c : s.components()) {
      if (c.name() == name) return &c;
    }
    return nullptr;
  }

  std::size_t received() {
    const std::lock_guard lock(obs_.mutex);
    return obs_.indices.size();
  }

  int overlaps_with(const std::string& recorder) {
    const auto c = load("[h]", R"(
  s1: { type: util.probe_source, host: h, params: { rate_hz: 3000 }, outputs: { probes: p1 } }
  s2: { type: util.probe_source, host: h, params: { rate_hz: 3000 }, outputs: { probes: p2 } }
  recorder: { type: )" + recorder + R"(, host: h, inputs: { a: p1, b: p2 } }
)");
    EXPECT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
    auto o = options("h");
    o.threads = 4;
    HostRuntime host(c.graph, o);
    host.start();
    EXPECT_TRUE(eventually([this] { return received() >= 1000; })) << received();
    host.stop();
    return obs_.overlaps.load();
  }

  Observations obs_;
  component::Registry registry_ = test_registry(obs_);
  fs::path dir_;
  std::mutex log_mutex_;
  std::string log_;
};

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

TEST_F(HostRuntimeTest, AHostMeasuresItsClockOffsetToTheMasterFromHeartbeats) {
  const auto c = load("[m, c]", R"(
  source: { type: util.probe_source, host: c, params: { rate_hz: 50 }, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  auto mo = options("m");
  mo.heartbeat_period = std::chrono::milliseconds(50);
  auto co = options("c");
  co.heartbeat_period = std::chrono::milliseconds(50);
  co.wall_clock = [] { return wall_now_ns() + 80'000'000; };  // c's clock runs 80 ms ahead
  HostRuntime master(c.graph, mo);
  HostRuntime client(c.graph, co);
  EXPECT_EQ(client.master(), "m");
  master.start();
  client.start();
  ASSERT_TRUE(eventually([&] { return std::fabs(client.status().clock_offset_ms() - 80) < 5; }))
      << client.status().clock_offset_ms();
  EXPECT_EQ(master.status().clock_offset_ms(), 0);
  // The master's table shows the client's offset from the client's own status, flagged.
  ASSERT_TRUE(eventually([&] {
    return format_status_table(master.hosts(), wall_now_ns()).find("(over 33 ms!)") !=
           std::string::npos;
  }));
  // The client says so in its log, once, with the graph's limit.
  ASSERT_TRUE(eventually([&] {
    return log().find("c: clock offset to the master +8") != std::string::npos;
  })) << log();
  const auto said = log();
  EXPECT_NE(said.find("ms, above the graph's 33 ms (lan.max_clock_offset_ms)"), std::string::npos)
      << said;
  client.stop();
  master.stop();
  EXPECT_EQ(occurrences(log(), "above the graph's"), 1U) << log();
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

TEST_F(HostRuntimeTest, AClockOffsetWithinTheGraphsLimitIsNotWarnedAbout) {
  const auto c = load("[m, c]\nlan: { max_clock_offset_ms: 150 }", R"(
  source: { type: util.probe_source, host: c, params: { rate_hz: 50 }, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
)");
  ASSERT_FALSE(c.diagnostics.has_errors()) << c.diagnostics.format();
  EXPECT_EQ(c.graph.max_clock_offset_ms, 150);
  auto mo = options("m");
  mo.heartbeat_period = std::chrono::milliseconds(50);
  auto co = options("c");
  co.heartbeat_period = std::chrono::milliseconds(50);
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
            .not_runnable("not built yet (issue 99)"));
  registry_ = std::move(r);
  const auto c = load("[h]", "  x: { type: test.contract_only, host: h, outputs: { out: o } }\n");
  try {
    HostRuntime host(c.graph, options("h"));
    FAIL();
  } catch (const RuntimeError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot run components.x (test.contract_only): not built yet (issue 99)");
  }
}

}  // namespace
}  // namespace ptg::runtime
