// Component tests on the deterministic harness (graph/harness): a checked graph file run for a
// span of graph time on a manual clock, in this thread, without DDS.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/harness/graph_harness.hpp"

namespace ptg::testing {

// The graph of a file, every diagnostic reported as a test failure; nullopt when it does not
// check.
inline std::optional<graph::ResolvedGraph> checked_graph(const std::filesystem::path& file) {
  auto checked = graph::check_graph_file(file, component::builtin_registry());
  EXPECT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  if (checked.diagnostics.has_errors()) return std::nullopt;
  return std::move(checked.graph);
}

// Runs `graph` for `span` of graph time (or until `done` holds of the harness, checked after
// each timer), then stops it; returns the log. `prepare` is called before start (to tap topics).
inline std::string simulate(const graph::ResolvedGraph& graph, std::chrono::nanoseconds span,
                            harness::Options options = {},
                            const std::function<void(harness::GraphHarness&)>& prepare = {},
                            const std::function<bool(const harness::GraphHarness&)>& done = {}) {
  harness::GraphHarness h(graph, std::move(options));
  if (prepare) prepare(h);
  h.start();
  if (done) {
    h.run_until([&] { return done(h); }, span);
  } else {
    h.run_for(span);
  }
  h.stop();
  return h.log();
}

// Checks a graph file and simulates it for `span`; "" when the file does not check.
inline std::string check_and_simulate(const std::filesystem::path& file,
                                      std::chrono::nanoseconds span,
                                      harness::Options options = {}) {
  const auto graph = checked_graph(file);
  if (!graph) return {};
  return simulate(*graph, span, std::move(options));
}

}  // namespace ptg::testing
