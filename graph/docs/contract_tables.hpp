// The port and param tables of component READMEs, generated from the contracts: one source of
// truth, no hand-kept copies. A README holds each table between two marker lines,
//
//   <!-- contract: tracker.people -->
//   ... generated table ...
//   <!-- end contract -->
//
// and `ptgraph components --readme FILE...` rewrites what lies between them; a test fails when
// a README's table differs from its contract.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "components/api/registry.hpp"

namespace ptg::graph {

// One contract's ports and params as a Markdown table (direction, name, type, default, unit,
// range or choices, doc), a line each.
std::string contract_table(const component::Contract& contract);

struct ContractBlocks {
  std::string text;                 // the README with every marked table regenerated
  std::vector<std::string> types;   // the contracts it holds tables of, in order
  std::vector<std::string> errors;  // "LINE: what is wrong" (unknown type, unclosed marker)
};

// `text` (a README) with each marked table replaced by its contract's table.
ContractBlocks refresh_contract_tables(std::string_view text, const component::Registry& registry);

}  // namespace ptg::graph
