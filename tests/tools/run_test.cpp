// `ptgraph run` and `ptgraph status` as separate processes on loopback: reliable delivery of
// every message in order across processes, a killed host reported within 2 s, and delivery
// resuming when it comes back, without restarting the other.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <thread>

#include "graph/process/child_process.hpp"
#include "tests/support/files.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

class RunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::current_path(PTG_SOURCE_DIR);
    dir_ = fs::temp_directory_path() / ("ptg_run_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path write_graph(const std::string& name, const std::string& body) {
    const auto file = dir_ / (name + ".yaml");
    std::ofstream(file) << "graph: " << name << "\ndds: { domain: " << 60 + getpid() % 90 << " }\n"
                        << body;
    return file;
  }

  graph::ChildProcess start(std::vector<std::string> args, const std::string& log) {
    return graph::ChildProcess(
        {.executable = PTG_PTGRAPH, .args = std::move(args), .output = dir_ / log});
  }

  std::string read(const std::string& log) { return testing::read_text(dir_ / log); }

  // Waits for `text` in a log file; returns the seconds it took, or nullopt after `timeout`.
  std::optional<double> wait_for_text(const std::string& log, const std::string& text,
                                      std::chrono::milliseconds timeout) {
    const auto t0 = SteadyClock::now();
    while (SteadyClock::now() - t0 < timeout) {
      if (read(log).find(text) != std::string::npos) {
        return std::chrono::duration<double>(SteadyClock::now() - t0).count();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return std::nullopt;
  }

  // Messages the sink's input has received, from `ptgraph status --json`; -1 when absent.
  long sink_messages(const fs::path& graph_file) {
    auto status = start({"status", graph_file.string(), "--json", "--loopback", "--wait", "3"},
                        "status.json");
    status.wait_for(std::chrono::seconds(20));
    const std::string json = read("status.json");
    std::smatch m;
    static const std::regex kSink(R"re("name": "sink"[^\]]*?"messages": ([0-9]+))re");
    return std::regex_search(json, m, kSink) ? std::stol(m[1]) : -1;
  }

  fs::path dir_;
};

TEST_F(RunTest, DeliversEveryReliableMessageInOrderAcrossProcesses) {
  const auto report = dir_ / "report.yaml";
  // Transient local with a deep history: a reader that matches after the first messages still
  // gets them (volatile DDS readers lose what was written before discovery).
  const auto file = write_graph("relay_test", R"(hosts: [a, b]
components:
  source:
    type: util.probe_source
    host: a
    params: { rate_hz: 400, count: 400 }
    outputs: { probes: { topic: raw, transient_local: true, depth: 1000 } }
  relay:
    type: util.relay
    host: b
    inputs: { in: { topic: raw, transient_local: true, depth: 1000 } }
    outputs: { out: { topic: relayed, transient_local: true, depth: 1000 } }
  sink:
    type: util.probe_sink
    host: a
    params: { report: ")" + report.string() +
                                                  R"(" }
    inputs: { probes: { topic: relayed, transient_local: true, depth: 1000 } }
)");
  auto run = start({"run", file.string(), "--local", "--duration", "5"}, "local.log");
  const auto status = run.wait_for(std::chrono::seconds(60));
  const std::string log = read("local.log");
  ASSERT_EQ(status, 0) << log;
  const std::string text = testing::read_text(report);
  EXPECT_NE(text.find("    received: 400\n"), std::string::npos) << text << log;
  EXPECT_NE(text.find("    first_index: 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    complete_in_order: true\n"), std::string::npos) << text;
  EXPECT_NE(log.find("a: stopped"), std::string::npos) << log;
  EXPECT_NE(log.find("b: stopped"), std::string::npos) << log;
}

TEST_F(RunTest, AKilledHostIsReportedWithinTwoSecondsAndDeliveryResumesWhenItReturns) {
  const auto file = write_graph("liveness_test", R"(hosts: [b, a]
components:
  source: { type: util.probe_source, host: a, params: { rate_hz: 100 }, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: b, inputs: { probes: p } }
)");
  auto b = start({"run", file.string(), "--host", "b", "--loopback", "--no-table"}, "b.log");
  std::optional<graph::ChildProcess> a;
  a.emplace(start({"run", file.string(), "--host", "a", "--loopback", "--no-table"}, "a.log"));
  ASSERT_TRUE(wait_for_text("b.log", "host a joined", std::chrono::seconds(20))) << read("b.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const long before = sink_messages(file);
  EXPECT_GT(before, 0) << read("status.json");

  a.reset();  // SIGKILL: no goodbye, no last status
  const auto lost = wait_for_text("b.log", "host a lost", std::chrono::seconds(10));
  ASSERT_TRUE(lost) << read("b.log");
  std::printf("kill -9 of host a reported by host b after %.2f s\n", *lost);
  EXPECT_LT(*lost, 2.0) << "the loss of a host must be reported within 2 s";

  a.emplace(start({"run", file.string(), "--host", "a", "--loopback", "--no-table"}, "a2.log"));
  ASSERT_TRUE(wait_for_text("b.log", "host a restarted", std::chrono::seconds(20)))
      << read("b.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const long after = sink_messages(file);
  EXPECT_GT(after, before + 50) << "delivery did not resume: " << before << " -> " << after;
  // b ran throughout.
  EXPECT_FALSE(b.wait_for(std::chrono::milliseconds(0)).has_value());
  b.terminate();
  EXPECT_EQ(b.wait_for(std::chrono::seconds(5)), 0) << read("b.log");
  EXPECT_NE(read("b.log").find("b: stopping on SIGTERM"), std::string::npos) << read("b.log");
}

TEST_F(RunTest, AnInventoryPlacesEachHostAtItsAddress) {
  const auto file = write_graph("inventory_test", R"(hosts: [m, c]
components:
  source: { type: util.probe_source, host: c, params: { rate_hz: 50 }, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
)");
  const auto inventory = dir_ / "inventory.yaml";
  std::ofstream(inventory) << "hosts:\n  m: { address: 127.0.0.1 }\n  c: { address: 127.0.0.1 }\n";
  auto m =
      start({"run", file.string(), "--host", "m", "--inventory", inventory.string(), "--no-table"},
            "m.log");
  auto c =
      start({"run", file.string(), "--host", "c", "--inventory", inventory.string(), "--no-table"},
            "c.log");
  EXPECT_TRUE(wait_for_text("m.log", "host c joined", std::chrono::seconds(20))) << read("m.log");
  c.terminate();
  m.terminate();
  EXPECT_EQ(c.wait_for(std::chrono::seconds(5)), 0) << read("c.log");
  EXPECT_EQ(m.wait_for(std::chrono::seconds(5)), 0) << read("m.log");

  // A host of the graph missing from the inventory: refused before anything starts.
  const auto partial = dir_ / "partial.yaml";
  std::ofstream(partial) << "hosts:\n  m: { address: 127.0.0.1 }\n";
  auto refused =
      start({"run", file.string(), "--host", "m", "--inventory", partial.string()}, "refused.log");
  EXPECT_EQ(refused.wait_for(std::chrono::seconds(20)), 2);
  const auto out = read("refused.log");
  EXPECT_NE(out.find("hosts.c: host 'c' of graph inventory_test is not in the inventory"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("started"), std::string::npos) << out;
}

TEST_F(RunTest, StatusSaysWhichHostsAreSilent) {
  const auto file = write_graph("silent_test", R"(hosts: [m, x]
components:
  source: { type: util.probe_source, host: x, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
)");
  auto status = start({"status", file.string(), "--loopback", "--wait", "0.5"}, "silent.log");
  EXPECT_EQ(status.wait_for(std::chrono::seconds(20)), 3);
  const auto out = read("silent.log");
  EXPECT_NE(out.find("m: no status received"), std::string::npos) << out;
  EXPECT_NE(out.find("x: no status received"), std::string::npos) << out;
}

TEST_F(RunTest, RunRefusesBadInvocations) {
  const auto file = write_graph("usage_test", R"(hosts: [m]
components:
  source: { type: util.probe_source, host: m, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
)");
  const auto run = [&](std::vector<std::string> args) {
    auto p = start(std::move(args), "usage.log");
    const int status = p.wait_for(std::chrono::seconds(20)).value_or(-1);
    return std::make_pair(status, read("usage.log"));
  };
  auto [s1, o1] = run({"run", file.string()});
  EXPECT_EQ(s1, 1);
  EXPECT_NE(o1.find("give either --host NAME or --local"), std::string::npos) << o1;
  auto [s2, o2] = run({"run", file.string(), "--host", "nowhere"});
  EXPECT_EQ(s2, 1);
  EXPECT_NE(o2.find("host 'nowhere' is not in the graph's hosts: m"), std::string::npos) << o2;
  auto [s3, o3] = run({"run", file.string(), "--host", "m", "--clock", "fast"});
  EXPECT_EQ(s3, 1);
  EXPECT_NE(o3.find("run: --clock: expected wall or sim, got 'fast'"), std::string::npos) << o3;
  auto [s4, o4] = run({"run", "configs/graphs/or_supervision.yaml", "--local"});
  EXPECT_EQ(s4, 2);
  EXPECT_NE(o4.find("cannot run components.safety (safety.distance)"), std::string::npos) << o4;
}

TEST_F(RunTest, RunnableOnlyLeavesOutWhatIsNotBuiltAndAFailedComponentFailsTheRun) {
  const auto file = write_graph("partly_built", R"(hosts: [m]
components:
  probes: { type: util.probe_source, host: m, params: { rate_hz: 50 }, outputs: { probes: p } }
  sink: { type: util.probe_sink, host: m, inputs: { probes: p } }
  safety: { type: safety.distance, host: m, inputs: { humans: h, robot: r }, outputs: { status: s } }
)");
  const auto run = [&](std::vector<std::string> args, const std::string& log) {
    auto p = start(std::move(args), log);
    const int status = p.wait_for(std::chrono::seconds(30)).value_or(-1);
    return std::make_pair(status, read(log));
  };
  auto [refused, why] =
      run({"run", file.string(), "--host", "m", "--duration", "1"}, "refused.log");
  EXPECT_EQ(refused, 2) << why;
  EXPECT_NE(why.find("cannot run components.safety (safety.distance)"), std::string::npos) << why;
  auto [ran, log] = run(
      {"run", file.string(), "--host", "m", "--duration", "1.5", "--no-table", "--runnable-only"},
      "partial.log");
  EXPECT_EQ(ran, 0) << log;
  EXPECT_NE(
      log.find("left out components.safety (safety.distance): the safety monitor is not built yet"),
      std::string::npos)
      << log;
  EXPECT_NE(log.find("started 2 component(s)"), std::string::npos) << log;
  // A recorder refusing to overwrite its file cannot start: the run exits 3 and names it.
  const auto existing = dir_ / "taken.mcap";
  std::ofstream(existing) << "an earlier recording";
  const auto failing = write_graph("failing", R"(hosts: [m]
components:
  probes: { type: util.probe_source, host: m, params: { rate_hz: 50 }, outputs: { probes: p } }
  rec: { type: sink.record, host: m, params: { file: )" +
                                                  existing.string() +
                                                  R"( }, inputs: { probe: p } }
)");
  auto [failed, flog] =
      run({"run", failing.string(), "--host", "m", "--duration", "1", "--no-table"}, "failing.log");
  EXPECT_EQ(failed, 3) << flog;
  EXPECT_NE(flog.find("failed: rec"), std::string::npos) << flog;
  EXPECT_EQ(testing::read_text(existing), "an earlier recording");
}

}  // namespace
}  // namespace ptg
