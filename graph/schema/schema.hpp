// `ptgraph schema`: a JSON Schema (2020-12) of graph files, generated from the component
// registry, so that editors with a YAML language server complete and check component types,
// params (types, ranges, choices) and ports as users type.
//
// JSON Schema checks each value on its own; what relates values to each other (a host declared
// in hosts:, one writer per topic, cycles, includes, traffic over the LAN) stays with
// `ptgraph validate`.
#pragma once

#include <string>

#include "components/api/registry.hpp"

namespace ptg::graph {

std::string graph_json_schema(const component::Registry& registry);

}  // namespace ptg::graph
