// What a topic, host or component name may be, defined once: the loader checks names against
// these patterns and `ptgraph schema` writes the same patterns, so `ptgraph validate` and a JSON
// Schema validator accept the same names. Patterns are ECMAScript regular expressions.
#pragma once

#include <string>
#include <string_view>

namespace ptg::graph {

enum class NameKind { kTopic, kHost, kComponent };

// Topics (`kinect1/points`): segments of ASCII letters, digits, `_`, `-`, `.`, joined by single
// `/`; no `/` at either end, no spaces. Hosts: one such segment. Components: any characters
// but spaces, control characters, `/`, `{` and `}`.
std::string_view name_pattern(NameKind kind);
// The same inside a replicate block, before {i} is replaced.
std::string_view template_name_pattern(NameKind kind);

// Empty when `name` fits, else what is wrong with it ("has a space at character 7").
std::string name_problem(NameKind kind, std::string_view name);

const char* name_kind_text(NameKind kind);  // "topic", "host", "component"

}  // namespace ptg::graph
