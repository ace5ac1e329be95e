// Everything `ptgraph validate` checks, in one call: load (includes, replicate), validate
// against the registry, plan the placement. Diagnostics are collected, never thrown.
#pragma once

#include <filesystem>
#include <string>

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
  // graph_files_hash of the document, when it was read whole.
  std::string files_hash;
};

// FNV-1a (64 bits, 16 hex digits) over the contents of the graph's files: the top file, its
// includes and its calibration files, in that order. Equal on two machines that run the same
// files wherever they lie; a spy flags hosts whose hashes differ.
std::string graph_files_hash(const GraphDocument& document);

CheckedGraph check_graph_file(const std::filesystem::path& file,
                              const component::Registry& registry);

}  // namespace ptg::graph
