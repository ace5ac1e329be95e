// Runs one host of a checked graph inside the test process, on loopback, and hands back its log.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/dds/participant.hpp"
#include "graph/runtime/host_runtime.hpp"

namespace ptg::testing {

// Until `limit` has passed or `done` holds of the log so far (polled every 50 ms). `origin`: the
// run's origin on the wall clock, for tests that compute scenario times from stamps. `speed`: a
// simulated clock that runs this fast (below 1: a loaded machine keeps up with cameras that would
// drop frames in real time), from `origin` when given, else from now; 0: the wall clock.
inline std::string run_host_for(const graph::ResolvedGraph& graph, const std::string& host,
                                std::chrono::milliseconds limit,
                                std::optional<std::int64_t> origin = std::nullopt,
                                const std::function<bool(const std::string& log)>& done = {},
                                double speed = 0) {
  runtime::HostOptions o;
  o.host = host;
  if (origin) o.clock = runtime::GraphClock::wall(*origin);
  if (speed > 0) {
    o.clock = runtime::GraphClock::simulated(speed, origin.value_or(runtime::wall_now_ns()));
  }
  o.participant = dds::loopback_config(0, "test/" + host);
  o.join_window = std::chrono::milliseconds(0);  // one host: nobody to join
  auto log = std::make_shared<std::string>();
  auto mutex = std::make_shared<std::mutex>();
  o.log = [log, mutex](const std::string& line) {
    const std::lock_guard lock(*mutex);
    *log += line + "\n";
  };
  runtime::HostRuntime runtime(graph, o);
  runtime.start();
  const auto until = std::chrono::steady_clock::now() + limit;
  const auto finished = [&] {
    const std::lock_guard lock(*mutex);
    return done && done(*log);
  };
  while (!finished() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  runtime.stop();
  const std::lock_guard lock(*mutex);
  return *log;
}

// Checks a graph file (every diagnostic reported as a test failure) and runs its host `host`;
// "" when the file does not check.
inline std::string check_and_run(const std::filesystem::path& file, const std::string& host,
                                 std::chrono::milliseconds limit, double speed = 0) {
  const auto checked = graph::check_graph_file(file, component::builtin_registry());
  EXPECT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  if (checked.diagnostics.has_errors()) return {};
  return run_host_for(checked.graph, host, limit, std::nullopt, {}, speed);
}

}  // namespace ptg::testing
