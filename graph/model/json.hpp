// The few JSON pieces the graph tools write (plan --json, schema): quoted strings, numbers,
// string lists.
#pragma once

#include <string>
#include <vector>

namespace ptg::graph::json {

std::string quote(const std::string& s);                  // "a\"b", control characters as \uXXXX
std::string number(double v);                             // shortest round-trip form
std::string list(const std::vector<std::string>& items);  // ["a", "b"]

}  // namespace ptg::graph::json
