// ptgraph's command line: each command's option table, with the command's prose, and the keys
// its code reads the parsed values with; the manual and the command pages are written from them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tools/cli/options.hpp"

namespace ptg::tools {

// The program's own options: `ptgraph --version`, `ptgraph --help`.
struct ProgramOptions {
  ProgramOptions();
  cli::OptionTable table;
  cli::FlagOption version;
};

struct ValidateOptions {
  ValidateOptions();
  cli::OptionTable table;
};

struct PlanOptions {
  PlanOptions();
  cli::OptionTable table;
  cli::FlagOption json;
};

struct DotOptions {
  DotOptions();
  cli::OptionTable table;
  cli::FlagOption svg;
  cli::PathOption out;
};

struct SchemaOptions {
  SchemaOptions();
  cli::OptionTable table;
};

struct ComponentsOptions {
  ComponentsOptions();
  cli::OptionTable table;
  cli::FlagOption markdown;
  cli::FlagOption readme;
  cli::FlagOption check;
};

// How run and status reach the rig's hosts over DDS; declared in their tables by both.
struct NetworkOptions {
  NetworkOptions(cli::OptionTable& table, std::string inventory_help);
  cli::PathOption inventory;
  cli::TextOption interfaces;
  cli::TextOption peers;
  cli::FlagOption loopback;
};

struct RunOptions {
  RunOptions();
  cli::OptionTable table;
  cli::TextOption host;
  cli::FlagOption local;
  cli::NumberOption duration;
  cli::TextOption clock;
  cli::NumberOption speed;
  cli::PathOption report;
  cli::FlagOption runnable_only;
  cli::IntegerOption clock_origin;
  NetworkOptions network;
  cli::IntegerOption threads;
  cli::FlagOption no_table;
};

struct StatusOptions {
  StatusOptions();
  cli::OptionTable table;
  cli::FlagOption json;
  cli::FlagOption watch;
  cli::NumberOption wait;
  cli::TextOption view;
  NetworkOptions network;
};

struct SelfcheckOptions {
  SelfcheckOptions();
  cli::OptionTable table;
  cli::IntegerOption messages;
  cli::IntegerOption timeout_ms;
  cli::IntegerOption domain;
  cli::FlagOption echo;
  cli::TextOption topic;
};

// What every `spy` verb takes: where the rig is, how long to listen, how to print.
struct SpyCommonOptions {
  SpyCommonOptions(cli::OptionTable& table, bool graph_option);
  NetworkOptions network;
  cli::IntegerOption domain;
  cli::NumberOption wait;
  cli::FlagOption json;
  std::optional<cli::PathOption> graph;  // verbs whose operand is not the graph
};

// One table per spy verb: `spy hosts`, `spy topics`, `spy echo`, `spy hz`, `spy bw`, `spy check`.
struct SpyOptions {
  SpyOptions(const char* verb, const char* operands, const char* summary, const char* description,
             bool graph_option);
  cli::OptionTable table;
  SpyCommonOptions common;
};

struct SpyHostsOptions : SpyOptions {
  SpyHostsOptions();
  cli::NumberOption max_offset;
  cli::FlagOption watch;
};
struct SpyTopicsOptions : SpyOptions {
  SpyTopicsOptions();
};
struct SpyEchoOptions : SpyOptions {
  SpyEchoOptions();
  cli::TextOption field;
  cli::TextOption filter;
  cli::IntegerOption count;
  cli::FlagOption once;
  cli::FlagOption yaml;
  cli::NumberOption timeout;
};
struct SpyHzOptions : SpyOptions {
  SpyHzOptions();
  cli::FlagOption watch;
};
struct SpyBwOptions : SpyOptions {
  SpyBwOptions();
  cli::FlagOption watch;
};
struct SpyCheckOptions : SpyOptions {
  SpyCheckOptions();
  cli::NumberOption max_offset;
  cli::FlagOption watch;
  cli::FlagOption allow_mixed;
};

struct SpyTopOptions : SpyOptions {
  SpyTopOptions();
  cli::TextOption sort;
  cli::TextOption host;
  cli::IntegerOption count;
};
struct SpyRecordOptions : SpyOptions {
  SpyRecordOptions();
  cli::PathOption output;
  cli::TextOption topics;
  cli::NumberOption duration;
};

// `spy snapshot`: on the writer's host, through shared memory; no network options.
struct SpySnapshotOptions {
  SpySnapshotOptions();
  cli::OptionTable table;
  cli::PathOption graph;
  cli::PathOption output;
  cli::TextOption host;
  cli::NumberOption timeout;
};

// `ptgraph deploy GRAPH --inventory FILE VERB`: Ansible's inventory and playbooks, from the
// graph and the inventory.
struct DeployOptions {
  DeployOptions();
  cli::OptionTable table;
  cli::PathOption inventory;
  cli::PathOption out;
  cli::PathOption package;
  cli::TextOption interfaces;
  cli::NumberOption healthy_within;
  cli::IntegerOption lines;
  cli::FlagOption json;
};

// `ptgraph preflight GRAPH --inventory FILE`: checks on the rig's machines before a start.
struct PreflightOptions {
  PreflightOptions();
  cli::OptionTable table;
  cli::PathOption inventory;
  cli::PathOption out;
  cli::PathOption package;
  cli::TextOption interfaces;
  cli::NumberOption seconds;
  cli::NumberOption rate_factor;
  cli::NumberOption max_latency;
  cli::IntegerOption min_free_mb;
  cli::FlagOption json;
};

// Every table of ptgraph.
struct CommandLine {
  ProgramOptions program;
  ValidateOptions validate;
  PlanOptions plan;
  DotOptions dot;
  SchemaOptions schema;
  RunOptions run;
  StatusOptions status;
  ComponentsOptions components;
  SelfcheckOptions selfcheck;
  SpyHostsOptions spy_hosts;
  SpyTopicsOptions spy_topics;
  SpyEchoOptions spy_echo;
  SpyHzOptions spy_hz;
  SpyBwOptions spy_bw;
  SpyCheckOptions spy_check;
  SpySnapshotOptions spy_snapshot;
  SpyRecordOptions spy_record;
  SpyTopOptions spy_top;
  DeployOptions deploy;
  PreflightOptions preflight;

  // The commands' tables in the manual's order.
  std::vector<const cli::OptionTable*> commands() const;
};

// `ptgraph --help`.
std::string manual(const CommandLine& command_line);
// `ptgraph COMMAND --help`.
std::string command_page(const cli::OptionTable& table);

}  // namespace ptg::tools
