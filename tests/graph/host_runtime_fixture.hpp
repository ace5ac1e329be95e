// The host runtime tests' fixture: test components that record what they see, a registry of
// them and util.*, and a fixture that writes a graph, runs hosts on loopback and keeps their
// log. Shared by host_runtime_test.cpp and host_runtime_hosts_test.cpp.
#pragma once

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

namespace ptg::runtime::test_support {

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
inline void enter(Observations& o) {
  if (o.in_callback.fetch_add(1) != 0) o.overlaps.fetch_add(1);
}
inline void leave(Observations& o) {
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

inline std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

inline component::Registry test_registry(Observations& o) {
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

}  // namespace ptg::runtime::test_support
