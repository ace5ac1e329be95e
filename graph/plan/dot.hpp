// The graph as Graphviz DOT: one cluster per host, a node per component, an edge per
// writer -> reader labelled with topic, type and estimated Mbit/s. LAN edges are bold and blue;
// forbidden crossings red.
#pragma once

#include <string>

#include "graph/model/resolved_graph.hpp"
#include "graph/plan/planner.hpp"

namespace ptg::graph {

std::string to_dot(const ResolvedGraph& graph, const Plan& plan);

}  // namespace ptg::graph
