#include "components/files/scalar_kind.hpp"

#include <algorithm>

namespace ptg::files {

namespace {

bool digits(std::string_view s, bool (*is_digit)(char)) {
  return !s.empty() && std::all_of(s.begin(), s.end(), is_digit);
}
bool decimal(char c) {
  return c >= '0' && c <= '9';
}
bool octal(char c) {
  return c >= '0' && c <= '7';
}
bool hexadecimal(char c) {
  return decimal(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}
std::string_view unsigned_part(std::string_view s) {
  return !s.empty() && (s.front() == '-' || s.front() == '+') ? s.substr(1) : s;
}

// [-+]? ( \.[0-9]+ | [0-9]+ ( \.[0-9]* )? ) ( [eE][-+]?[0-9]+ )?
bool core_float(std::string_view s) {
  s = unsigned_part(s);
  const auto e = s.find_first_of("eE");
  const std::string_view mantissa = s.substr(0, e);
  if (e != std::string_view::npos && !digits(unsigned_part(s.substr(e + 1)), decimal)) return false;
  const auto dot = mantissa.find('.');
  if (dot == std::string_view::npos) return digits(mantissa, decimal);
  const std::string_view whole = mantissa.substr(0, dot);
  const std::string_view fraction = mantissa.substr(dot + 1);
  if (whole.empty()) return digits(fraction, decimal);
  return digits(whole, decimal) && (fraction.empty() || digits(fraction, decimal));
}

}  // namespace

// YAML 1.2 core schema, section 10.3.2, written out (a std::regex per scalar cost the loader
// more than parsing the file).
ScalarKind plain_scalar_kind(std::string_view text) {
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
    return ScalarKind::kNull;
  }
  if (plain_true(text) || text == "false" || text == "False" || text == "FALSE") {
    return ScalarKind::kBool;
  }
  if (digits(unsigned_part(text), decimal) ||
      (text.starts_with("0o") && digits(text.substr(2), octal)) ||
      (text.starts_with("0x") && digits(text.substr(2), hexadecimal))) {
    return ScalarKind::kInteger;
  }
  const std::string_view special = unsigned_part(text);
  if (core_float(text) || special == ".inf" || special == ".Inf" || special == ".INF" ||
      text == ".nan" || text == ".NaN" || text == ".NAN") {
    return ScalarKind::kFloat;
  }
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
