// `ptgraph deploy`: a graph onto its machines, through the Ansible files it writes; `ptgraph
// preflight`: whether the machines can run it, checked on them before it starts.
#pragma once

#include "tools/cli/options.hpp"
#include "tools/ptgraph/command_line.hpp"

namespace ptg::tools {

int deploy_command(const DeployOptions& options, const cli::ParsedArgs& args);
int preflight_command(const PreflightOptions& options, const cli::ParsedArgs& args);

}  // namespace ptg::tools
