#include "components/files/scalar_kind.hpp"

#include <regex>
#include <string>

namespace ptg::files {

ScalarKind plain_scalar_kind(std::string_view text) {
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
    return ScalarKind::kNull;
  }
  if (plain_true(text) || text == "false" || text == "False" || text == "FALSE") {
    return ScalarKind::kBool;
  }
  static const std::regex kInteger("[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+");
  static const std::regex kFloat(
      "[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\\.(inf|Inf|INF)|"
      "\\.(nan|NaN|NAN)");
  const std::string s(text);
  if (std::regex_match(s, kInteger)) return ScalarKind::kInteger;
  if (std::regex_match(s, kFloat)) return ScalarKind::kFloat;
  return ScalarKind::kString;
}

bool plain_true(std::string_view text) {
  return text == "true" || text == "True" || text == "TRUE";
}

const char* scalar_kind_name(ScalarKind kind) {
  switch (kind) {
    case ScalarKind::kString:
      return "a string";
    case ScalarKind::kInteger:
      return "an integer";
    case ScalarKind::kFloat:
      return "a number";
    case ScalarKind::kBool:
      return "a boolean";
    case ScalarKind::kNull:
      return "null";
  }
  return "a value";
}

}  // namespace ptg::files
