#include "graph/check.hpp"

#include <fstream>
#include <iterator>

#include "graph/loader/loader.hpp"
#include "graph/model/fnv1a.hpp"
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
  c.files_hash = graph_files_hash(c.document);
  return c;
}

std::string graph_files_hash(const GraphDocument& document) {
  Fnv1a hash;
  std::vector<std::string> files = document.files;
  for (const auto& c : document.calibration_files) files.push_back(c.value);
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    // A file gone since it was loaded still counts, by its name: two hosts differ then.
    const std::string text = in ? std::string(std::istreambuf_iterator<char>(in), {}) : f;
    hash.add(text);
    hash.add(std::string_view("\0", 1));
  }
  return hash.hex();
}

}  // namespace ptg::graph
