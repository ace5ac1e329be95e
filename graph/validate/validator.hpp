// Checks a GraphDocument against the component registry. Every problem becomes a diagnostic
// (errors and warnings, all of them); the resolved graph holds what could be resolved.
#pragma once

#include "components/api/registry.hpp"
#include "graph/model/diagnostics.hpp"
#include "graph/model/graph_document.hpp"
#include "graph/model/resolved_graph.hpp"

namespace ptg::graph {

ResolvedGraph validate(const GraphDocument& doc, const component::Registry& registry,
                       Diagnostics& diagnostics);

}  // namespace ptg::graph
