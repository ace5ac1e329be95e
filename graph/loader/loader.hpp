// Reads a graph file (YAML) into a GraphDocument: includes, anchors, replicate blocks with {i}.
// Malformed input of any kind (truncated, tabs, duplicate keys, huge, deeply nested, not UTF-8,
// a directory, aliases that multiply, a second document) is an error with file:line:column in
// `diagnostics`, never a crash or a long wait. Files included by one graph merge: a host, a
// component or a setting declared the same in two files is declared once; declared differently,
// an error names both places.
#pragma once

#include <filesystem>

#include "graph/model/diagnostics.hpp"
#include "graph/model/graph_document.hpp"

namespace ptg::graph {

struct LoadLimits {
  std::size_t max_file_bytes = 1U << 20U;  // graph files are hand-written: 1 MiB is plenty
  int max_nesting = 32;                    // levels, with every alias expanded
  std::size_t max_nodes = 100'000;         // YAML nodes, with every alias expanded
  int max_include_depth = 16;
  int max_replicas = 1024;
};

GraphDocument load_graph_file(const std::filesystem::path& file, Diagnostics& diagnostics,
                              const LoadLimits& limits = {});

// The same from text already in memory; `name` is what diagnostics call the file.
GraphDocument load_graph_text(const std::string& text, const std::string& name,
                              Diagnostics& diagnostics, const LoadLimits& limits = {});

}  // namespace ptg::graph
