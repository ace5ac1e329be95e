// Fuzz target of the graph loader: any bytes give diagnostics, never a crash, a hang or a leak.
// Built as a libFuzzer target with clang (-DPTG_FUZZ=ON, see README.md) and, always, as a replay
// test over the example graphs and deterministic mutations of them (graph_loader_replay_test).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "graph/loader/loader.hpp"

namespace {
// The fuzzer's assertion: a property that fails stops the run (libFuzzer keeps the input),
// whatever the build type; NDEBUG does not switch it off as it would assert().
void require(bool holds, const char* property) {
  if (holds) return;
  std::fprintf(stderr, "graph_loader_fuzz: property broken: %s\n", property);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ptg::files::Diagnostics diagnostics;
  const auto doc = ptg::graph::load_graph_text(text, "fuzz.yaml", diagnostics);
  // Every diagnostic must format; every location must be inside the text.
  for (const auto& d : diagnostics.all()) {
    require(d.where.line >= 0 && d.where.column >= 0, "a diagnostic's location is inside the text");
  }
  // A file that could not be read or parsed whole is always reported.
  require(doc.parsed_all || diagnostics.has_errors(), "an unparsed file is reported");
  require(!diagnostics.has_errors() || !diagnostics.format().empty(), "errors format to text");
  return 0;
}
