#include "graph/model/names.hpp"

namespace ptg::graph {

namespace {

constexpr std::string_view kSegment = "^[A-Za-z0-9_.-]+$";
constexpr std::string_view kComponent = "^[^\\u0000-\\u0020\\u007f/{}]+$";
constexpr std::string_view kComponentTemplate = "^([^\\u0000-\\u0020\\u007f/{}]|\\{i\\})+$";
constexpr std::string_view kPath = "^[A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*$";
constexpr std::string_view kSegmentTemplate = "^([A-Za-z0-9_.-]|\\{i\\})+$";
constexpr std::string_view kPathTemplate =
    "^([A-Za-z0-9_.-]|\\{i\\})+(/([A-Za-z0-9_.-]|\\{i\\})+)*$";

bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

}  // namespace

std::string_view name_pattern(NameKind kind) {
  return kind == NameKind::kTopic ? kPath : kind == NameKind::kHost ? kSegment : kComponent;
}

std::string_view template_name_pattern(NameKind kind) {
  return kind == NameKind::kTopic  ? kPathTemplate
         : kind == NameKind::kHost ? kSegmentTemplate
                                   : kComponentTemplate;
}

const char* name_kind_text(NameKind kind) {
  switch (kind) {
    case NameKind::kTopic:
      return "topic";
    case NameKind::kHost:
      return "host";
    case NameKind::kComponent:
      return "component";
  }
  return "name";
}

// The patterns above, walked by hand to say what is wrong; tests/graph/names_test.cpp has
// `ptgraph validate` and a JSON Schema validator agree on them.
std::string name_problem(NameKind kind, std::string_view name) {
  if (name.empty()) return "is empty";
  const bool paths = kind == NameKind::kTopic;
  if (paths && name.front() == '/') return "starts with '/'";
  if (paths && name.back() == '/') return "ends with '/'";
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const auto byte = static_cast<unsigned char>(c);
    const std::string at = " at byte " + std::to_string(i + 1);
    if (c == '/' && paths) {
      if (name[i + 1] == '/') return "has an empty segment '//'" + at;
      continue;
    }
    if (c == ' ') return "has a space" + at;
    if (byte < 0x20 || byte == 0x7f) return "has a control character" + at;
    if (kind == NameKind::kComponent) {
      if (c == '/' || c == '{' || c == '}') return "has '" + std::string(1, c) + "'" + at;
      continue;
    }
    if (!name_char(c)) {
      return (byte >= 0x80 ? std::string("has a character that is not ASCII")
                           : "has '" + std::string(1, c) + "'") +
             at + ", where only letters, digits, '_', '-', '.'" + (paths ? " and '/'" : "") +
             " may stand";
    }
  }
  return "";
}

}  // namespace ptg::graph
