// The YAML reading under the graph loader: each value of a graph file read as what the schema
// wants (a name, a topic, an integer, a number, a flag, a list), every problem reported with the
// file, line and column of the value and the dotted path of its key, and the {i} of a
// replicate block replaced. A value written through a YAML alias is reported at the alias.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "components/files/yaml_reading.hpp"
#include "graph/model/diagnostics.hpp"
#include "graph/model/names.hpp"

namespace ptg::graph {

class YamlNodeReader {
 protected:
  explicit YamlNodeReader(Diagnostics& diags) : diags_(diags) {}

  SourceLocation at(const YAML::Mark& m) const { return copied_at_ ? *copied_at_ : yaml_->at(m); }

  std::string scalar_key(const YAML::Node& key);
  // Every mapping below `node` with a key given twice (YAML keeps one), at `path`.
  void check_duplicate_keys(const YAML::Node& node, const std::string& path);
  static std::string join(const std::string& path, const std::string& key);
  // {i} replaced by the replica number inside a replicate block; any other {...} is an error.
  std::string substitute(const std::string& text, const std::optional<int>& replica,
                         const YAML::Node& node, const std::string& key);
  std::string scalar(const YAML::Node& node, const std::string& key,
                     const std::optional<int>& replica = std::nullopt);
  // A scalar meant as a string: `host: 7` is an integer to YAML (and to the schema).
  std::string text(const YAML::Node& node, const std::string& key,
                   const std::optional<int>& replica = std::nullopt);
  // A topic, host or component name: text, and one that fits names.hpp's pattern.
  std::string name(const YAML::Node& node, const std::string& key, NameKind kind,
                   const std::optional<int>& replica = std::nullopt);
  bool checked_name(const std::string& value, const SourceLocation& where, const std::string& key,
                    NameKind kind);
  std::optional<long> integer(const YAML::Node& node, const std::string& key);
  std::optional<double> number(const YAML::Node& node, const std::string& key);
  std::optional<bool> flag(const YAML::Node& node, const std::string& key);
  // How a value was written, for a message: the string "2", the number 2.5, 'abc'.
  static std::string written(const YAML::Node& node, files::ScalarKind kind);
  bool expect_map(const YAML::Node& node, const std::string& key, const char* what);
  std::vector<YAML::Node> list_or_single(const YAML::Node& node, const std::string& key);

  Diagnostics& diags_;
  const files::YamlDocument* yaml_ = nullptr;  // the file whose nodes are being read
  std::optional<SourceLocation> copied_at_;    // inside a value written as an alias: the alias
};

}  // namespace ptg::graph
