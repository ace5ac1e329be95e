#include "graph/loader/node_reader.hpp"

#include <cmath>
#include <exception>
#include <map>

namespace ptg::graph {

std::string YamlNodeReader::scalar_key(const YAML::Node& key) {
  if (!key.IsScalar()) {
    diags_.error(at(key.Mark()), "", "keys must be plain names");
    return "";
  }
  return key.Scalar();
}

void YamlNodeReader::check_duplicate_keys(const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) continue;
      const std::string& key = kv.first.Scalar();
      const auto [it, inserted] = seen.emplace(key, kv.first.Mark());
      if (!inserted) {
        const auto first = at(it->second);
        diags_.error(
            at(kv.first.Mark()), join(path, key), "duplicate key",
            "first given at line " + std::to_string(first.line) + "; YAML keeps only one of them");
      }
      check_duplicate_keys(kv.second, join(path, key));
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_duplicate_keys(node[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

std::string YamlNodeReader::join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string YamlNodeReader::substitute(const std::string& text, const std::optional<int>& replica,
                                       const YAML::Node& node, const std::string& key) {
  if (!replica) return text;
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '{') {
      const auto end = text.find('}', i);
      const std::string placeholder = text.substr(i, end == std::string::npos ? 1 : end - i + 1);
      if (placeholder == "{i}") {
        out += std::to_string(*replica);
        i = end;
        continue;
      }
      diags_.error(at(node.Mark()), key,
                   "unknown placeholder '" + placeholder + "' in a replicate block",
                   "only {i} is replaced (by the replica number)");
      return text;
    }
    out += text[i];
  }
  return out;
}

std::string YamlNodeReader::scalar(const YAML::Node& node, const std::string& key,
                                   const std::optional<int>& replica) {
  if (node.IsNull()) {
    diags_.error(at(node.Mark()), key, "missing value");
    return "";
  }
  if (!node.IsScalar()) {
    diags_.error(at(node.Mark()), key, "expected a single value (a name or number)");
    return "";
  }
  return substitute(node.Scalar(), replica, node, key);
}

std::string YamlNodeReader::text(const YAML::Node& node, const std::string& key,
                                 const std::optional<int>& replica) {
  std::string value = scalar(node, key, replica);
  if (!node.IsScalar()) return value;
  if (const auto kind = files::scalar_kind(node); kind != files::ScalarKind::kString) {
    diags_.error(at(node.Mark()), key,
                 std::string("expected a name, got ") + files::scalar_kind_name(kind) + " '" +
                     node.Scalar() + "'",
                 "quote it to mean the name: \"" + node.Scalar() + "\"");
    return "";
  }
  return value;
}

std::string YamlNodeReader::name(const YAML::Node& node, const std::string& key, NameKind kind,
                                 const std::optional<int>& replica) {
  std::string value = text(node, key, replica);
  if (!node.IsScalar() || files::scalar_kind(node) != files::ScalarKind::kString) return value;
  // substitute() leaves a '{' only where it reported an unknown placeholder.
  if (replica && value.find('{') != std::string::npos) return "";
  return checked_name(value, at(node.Mark()), key, kind) ? value : "";
}

bool YamlNodeReader::checked_name(const std::string& value, const SourceLocation& where,
                                  const std::string& key, NameKind kind) {
  const auto problem = name_problem(kind, value);
  if (problem.empty()) return true;
  diags_.error(where, key, std::string(name_kind_text(kind)) + " name '" + value + "' " + problem,
               kind == NameKind::kTopic ? "topic names are segments of letters, digits, '_', "
                                          "'-', '.' joined by single '/': kinect1/points"
               : kind == NameKind::kHost
                   ? "host names are letters, digits, '_', '-', '.': client1"
                   : "component names have no spaces, '/', '{' or '}': detector_1");
  return false;
}

std::optional<long> YamlNodeReader::integer(const YAML::Node& node, const std::string& key) {
  const std::string value = scalar(node, key);
  if (value.empty()) return std::nullopt;
  const auto kind = files::scalar_kind(node);
  if (kind == files::ScalarKind::kInteger) {
    const bool hex = value.starts_with("0x");
    const bool octal = value.starts_with("0o");
    try {
      std::size_t used = 0;
      const std::string digits = hex || octal ? value.substr(2) : value;
      const long v = std::stol(digits, &used, hex ? 16 : octal ? 8 : 10);
      if (used == digits.size()) return v;
    } catch (const std::exception&) {
    }
  }
  // 4.0 is an integer to JSON Schema, and so here.
  if (kind == files::ScalarKind::kFloat) {
    try {
      std::size_t used = 0;
      const double v = std::stod(value, &used);
      if (used == value.size() && std::isfinite(v) && std::floor(v) == v && std::abs(v) < 1e15) {
        return static_cast<long>(v);
      }
    } catch (const std::exception&) {
    }
  }
  diags_.error(at(node.Mark()), key, "expected an integer, got " + written(node, kind));
  return std::nullopt;
}

std::optional<double> YamlNodeReader::number(const YAML::Node& node, const std::string& key) {
  const std::string value = scalar(node, key);
  if (value.empty()) return std::nullopt;
  const auto kind = files::scalar_kind(node);
  if (kind == files::ScalarKind::kInteger || kind == files::ScalarKind::kFloat) {
    try {
      std::size_t used = 0;
      const double v = std::stod(value, &used);
      if (used == value.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
  }
  diags_.error(at(node.Mark()), key, "expected a number, got " + written(node, kind));
  return std::nullopt;
}

std::optional<bool> YamlNodeReader::flag(const YAML::Node& node, const std::string& key) {
  const std::string value = scalar(node, key);
  if (value.empty()) return std::nullopt;
  const auto kind = files::scalar_kind(node);
  if (kind == files::ScalarKind::kBool) return files::plain_true(value);
  diags_.error(at(node.Mark()), key, "expected true or false, got " + written(node, kind));
  return std::nullopt;
}

std::string YamlNodeReader::written(const YAML::Node& node, files::ScalarKind kind) {
  if (kind == files::ScalarKind::kString && node.Tag() == "!") {
    return "the string \"" + node.Scalar() + "\"";
  }
  return "'" + node.Scalar() + "'";
}

bool YamlNodeReader::expect_map(const YAML::Node& node, const std::string& key, const char* what) {
  if (node.IsMap()) return true;
  diags_.error(at(node.Mark()), key, std::string("expected a mapping of ") + what);
  return false;
}

std::vector<YAML::Node> YamlNodeReader::list_or_single(const YAML::Node& node,
                                                       const std::string& key) {
  std::vector<YAML::Node> items;
  if (node.IsSequence()) {
    for (const auto& item : node) items.push_back(item);
  } else if (node.IsScalar()) {
    items.push_back(node);
  } else {
    diags_.error(at(node.Mark()), key, "expected a list");
  }
  return items;
}

}  // namespace ptg::graph
