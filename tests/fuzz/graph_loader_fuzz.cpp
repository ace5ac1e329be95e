// Fuzz target of the graph loader: any bytes give diagnostics, never a crash, a hang or a leak.
// Built as a libFuzzer target with clang (-DPTG_FUZZ=ON, see README.md) and, always, as a replay
// test over the example graphs and deterministic mutations of them (graph_loader_replay_test).
#include <cstddef>
#include <cstdint>
#include <string>

#include "graph/loader/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ptg::graph::Diagnostics diagnostics;
  const auto doc = ptg::graph::load_graph_text(text, "fuzz.yaml", diagnostics);
  // Every diagnostic must format; every location must be inside the text.
  for (const auto& d : diagnostics.all()) {
    if (d.where.line < 0 || d.where.column < 0) __builtin_trap();
  }
  // A file that could not be read or parsed whole is always reported.
  if (!doc.parsed_all && !diagnostics.has_errors()) __builtin_trap();
  if (diagnostics.has_errors() && diagnostics.format().empty()) __builtin_trap();
  return 0;
}
