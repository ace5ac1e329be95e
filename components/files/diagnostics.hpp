// Compiler-style diagnostics for every file ptgraph reads (graph files, calibration, zones, cube
// models, scenarios, the inventory): file:line:column, the key, what was expected, a hint. Every
// error is collected; nothing stops at the first. No YAML here: yaml_reading.hpp has what the
// YAML readers share.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ptg::files {

struct SourceLocation {
  std::string file;  // as given on the command line or in include:, never empty for a node
  int line = 0;      // 1-based; 0 when the whole file is meant
  int column = 0;    // 1-based
};

enum class Severity { kError, kWarning };

struct Diagnostic {
  Severity severity = Severity::kError;
  SourceLocation where;
  std::string key;      // dotted path of the offending key: components.detector1.params.fps
  std::string message;  // what is wrong and what was expected
  std::string hint;     // e.g. "did you mean 'detector.ground_based'?"; may be empty
};

class Diagnostics {
 public:
  void error(SourceLocation where, std::string key, std::string message, std::string hint = {});
  void warning(SourceLocation where, std::string key, std::string message, std::string hint = {});

  bool has_errors() const { return errors_ > 0; }
  std::size_t errors() const { return errors_; }
  std::size_t warnings() const { return all_.size() - errors_; }
  const std::vector<Diagnostic>& all() const { return all_; }

  // One diagnostic per entry, in file order:
  //   demo.yaml:12:7: error: components.detector1.type: unknown component type 'detector.gb'
  //     hint: did you mean 'detector.ground_based'?
  std::string format() const;

 private:
  std::vector<Diagnostic> all_;
  std::size_t errors_ = 0;
};

std::string format(const Diagnostic& d);

// The text of a configuration file (a graph, a scenario, a zones file) of at most `max_bytes`,
// or nullopt with the reason added to `diagnostics` as FILE: error ("zones file does not
// exist"). Any readable file that is not a directory (a pipe, /dev/stdin) is read, never more
// than max_bytes + 1 bytes of it. `what` names the kind of file in the message.
std::optional<std::string> read_config_file(const std::filesystem::path& file,
                                            std::uintmax_t max_bytes, std::string_view what,
                                            Diagnostics& diagnostics);

// "1 MiB", "64 KiB", "300 bytes".
std::string size_text(std::uintmax_t bytes);

// What `load(file, diagnostics)` returns, or std::runtime_error with every diagnostic when it
// reported an error: for a component, whose construction then fails with the file's errors.
template <class Load>
auto load_or_throw(const std::filesystem::path& file, const Load& load) {
  Diagnostics diagnostics;
  auto value = load(file, diagnostics);
  if (diagnostics.has_errors()) throw std::runtime_error(diagnostics.format());
  return value;
}

// The candidate closest to `word` by edit distance, or "" when none is close enough to be a
// plausible typo (distance at most max(2, length / 3)).
std::string closest(std::string_view word, const std::vector<std::string>& candidates);

// "did you mean 'x'?" for the closest candidate, or "expected one of: a, b, c" when few
// candidates exist and none is close, or "".
std::string suggestion(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace ptg::files
