#include "graph/check.hpp"

#include "graph/loader/loader.hpp"
#include "graph/validate/validator.hpp"

namespace ptg::graph {

CheckedGraph check_graph_file(const std::filesystem::path& file,
                              const component::Registry& registry) {
  CheckedGraph c;
  c.document = load_graph_file(file, c.diagnostics);
  // Checking a graph that could not be read whole would only add noise.
  if (!c.document.parsed_all) return c;
  c.graph = validate(c.document, registry, c.diagnostics);
  LanBudgetSource budget;
  if (c.document.lan_budget_mbps) {
    budget = {true, c.document.lan_budget_mbps->where};
  } else if (c.document.name) {
    budget = {false, c.document.name->where};
  } else {
    budget = {false, {c.document.files.empty() ? file.string() : c.document.files.front(), 0, 0}};
  }
  c.plan = make_plan(c.graph, c.diagnostics, budget);
  return c;
}

}  // namespace ptg::graph
