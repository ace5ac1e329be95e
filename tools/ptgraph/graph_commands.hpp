// ptgraph's commands over graph files: validate, plan, dot, schema, components, run, status.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ptg::tools {

// "ptgraph: WHAT" and the --help pointer on stderr; returns the usage exit status (1).
int usage_error(const std::string& what);

int validate_command(const std::vector<std::string_view>& args);
int plan_command(const std::vector<std::string_view>& args);
int components_command(const std::vector<std::string_view>& args);
int dot_command(const std::vector<std::string_view>& args);
int schema_command(const std::vector<std::string_view>& args);
// tools/ptgraph/run_commands.cpp
int run_command(const std::vector<std::string_view>& args);
int status_command(const std::vector<std::string_view>& args);

}  // namespace ptg::tools
