// What the YAML file readers share (graph files, calibration, the inventory, zones, cube models,
// scenarios): one bounded way from a file to a parsed document, and positions in characters.
// Included by their .cpp files only: yaml-cpp stays out of every other header.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "components/files/diagnostics.hpp"
#include "components/files/scalar_kind.hpp"

namespace ptg::files {

// What a hand-written configuration file may hold. A file past one of these is refused with an
// error at the place it went past, before any reader walks it.
struct YamlLimits {
  std::uintmax_t max_bytes = 1U << 20U;  // bytes read from the file, whatever the file is
  int max_nesting = 32;                  // levels, counted with every alias expanded
  std::size_t max_nodes = 100'000;       // scalars, sequences and mappings, aliases expanded
};

// One YAML document and the text it came from.
class YamlDocument {
 public:
  YamlDocument(std::string file, std::string text, const YAML::Node& root,
               std::map<std::size_t, SourceLocation> value_aliases)
      : file_(std::move(file)),
        text_(std::move(text)),
        root_(root),
        value_aliases_(std::move(value_aliases)) {}

  const std::string& file() const { return file_; }
  const YAML::Node& root() const { return root_; }

  // 1-based line and column of a mark, the column in characters (yaml-cpp counts bytes);
  // line 0 for a node that was made, not read.
  SourceLocation at(const YAML::Mark& mark) const;
  SourceLocation at(const YAML::Node& node) const { return at(node.Mark()); }

  // For a key of a mapping whose value is an alias (`b: *a`): where the alias is written. A
  // node reached through an alias carries the marks of its anchor, so a reader that reports a
  // problem inside such a value uses this place instead.
  std::optional<SourceLocation> alias_of_value(const YAML::Node& key) const;

 private:
  std::string file_;
  std::string text_;
  YAML::Node root_;
  std::map<std::size_t, SourceLocation> value_aliases_;  // key's byte offset -> the alias
};

// Parses `text` as exactly one YAML document. Refused, with an error at its line: text that is
// not UTF-8, tabs in indentation, nesting past the limit (in the text or through aliases), an
// alias expanding past max_nodes (a "billion laughs"), a second document (after `---` or
// `...`, or the rest of a file whose first line is indented), YAML syntax errors. `what` names
// the kind of file in messages ("graph file"). An empty document is a null root.
std::optional<YamlDocument> parse_yaml(std::string file, std::string text, std::string_view what,
                                       const YamlLimits& limits, Diagnostics& diagnostics);

// read_config_file, then parse_yaml.
std::optional<YamlDocument> read_yaml_file(const std::filesystem::path& file, std::string_view what,
                                           const YamlLimits& limits, Diagnostics& diagnostics);

// The kind of a scalar node (scalar_kind.hpp): quoted or tagged `!` is a string, a missing
// value null.
ScalarKind scalar_kind(const YAML::Node& node);

}  // namespace ptg::files
