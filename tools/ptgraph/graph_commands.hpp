// ptgraph's commands over graph files: validate, plan, dot, schema, components, run, status. Each
// takes its option table (tools/ptgraph/command_line.hpp) and the command line parsed by it.
#pragma once

#include <string>
#include <string_view>

#include "tools/cli/options.hpp"
#include "tools/ptgraph/command_line.hpp"

namespace ptg::tools {

// "ptgraph: WHAT" and the pointer to the command's page (`command` empty: the manual) on
// stderr; returns the usage exit status.
int usage_error(const std::string& what, std::string_view command);

int validate_command(const ValidateOptions& options, const cli::ParsedArgs& args);
int plan_command(const PlanOptions& options, const cli::ParsedArgs& args);
int components_command(const ComponentsOptions& options, const cli::ParsedArgs& args);
int dot_command(const DotOptions& options, const cli::ParsedArgs& args);
int schema_command(const SchemaOptions& options, const cli::ParsedArgs& args);
// tools/ptgraph/run_commands.cpp
int run_command(const RunOptions& options, const cli::ParsedArgs& args);
int status_command(const StatusOptions& options, const cli::ParsedArgs& args);

}  // namespace ptg::tools
