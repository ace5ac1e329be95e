// What a scalar in a configuration file means to YAML 1.2's core schema, the one JSON Schema
// validators apply to YAML: `7` is an integer, `7.5` and `.inf` numbers, `true` a boolean, `~`
// null; anything quoted is a string. ptgraph's readers type values the same way, so that
// `ptgraph validate` and a JSON Schema validator agree on every value.
#pragma once

#include <string_view>

namespace ptg::files {

enum class ScalarKind { kString, kInteger, kFloat, kBool, kNull };

// The kind of a plain (unquoted, untagged) scalar written as `text`.
ScalarKind plain_scalar_kind(std::string_view text);

// "a string", "an integer", "a number", "a boolean", "null".
const char* scalar_kind_name(ScalarKind kind);

// A plain scalar of kind kBool that means true (true, True, TRUE).
bool plain_true(std::string_view text);

}  // namespace ptg::files
