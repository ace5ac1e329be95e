// ptgraph's spy verbs (tools/ptgraph/spy_commands.cpp): each takes its option table and the
// command line parsed by it.
#pragma once

#include "tools/cli/options.hpp"
#include "tools/ptgraph/command_line.hpp"

namespace ptg::tools {

int spy_hosts_command(const SpyHostsOptions& options, const cli::ParsedArgs& args);
int spy_topics_command(const SpyTopicsOptions& options, const cli::ParsedArgs& args);
int spy_echo_command(const SpyEchoOptions& options, const cli::ParsedArgs& args);
int spy_hz_command(const SpyHzOptions& options, const cli::ParsedArgs& args);
int spy_bw_command(const SpyBwOptions& options, const cli::ParsedArgs& args);
int spy_check_command(const SpyCheckOptions& options, const cli::ParsedArgs& args);
int spy_top_command(const SpyTopOptions& options, const cli::ParsedArgs& args);
int spy_record_command(const SpyRecordOptions& options, const cli::ParsedArgs& args);
int spy_snapshot_command(const SpySnapshotOptions& options, const cli::ParsedArgs& args);

}  // namespace ptg::tools
