// Everything `ptgraph validate` checks, in one call: load (includes, replicate), validate
// against the registry, plan the placement. Diagnostics are collected, never thrown.
#pragma once

#include <filesystem>

#include "components/api/registry.hpp"
#include "graph/model/diagnostics.hpp"
#include "graph/model/graph_document.hpp"
#include "graph/model/resolved_graph.hpp"
#include "graph/plan/planner.hpp"

namespace ptg::graph {

struct CheckedGraph {
  Diagnostics diagnostics;
  GraphDocument document;
  ResolvedGraph graph;
  Plan plan;
};

CheckedGraph check_graph_file(const std::filesystem::path& file,
                              const component::Registry& registry);

}  // namespace ptg::graph
