// ptgraph: the command-line front end of the dataflow graph.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "graph/selfcheck/selfcheck.hpp"
#include "tools/cli/exit_codes.hpp"
#include "tools/cli/options.hpp"
#include "tools/ptgraph/command_line.hpp"
#include "tools/ptgraph/deploy_commands.hpp"
#include "tools/ptgraph/graph_commands.hpp"
#include "tools/ptgraph/rig_access.hpp"
#include "tools/ptgraph/spy_commands.hpp"
#include "tools/ptgraph/version.hpp"

namespace {

using ptg::tools::usage_error;

namespace exit_status = ptg::cli::exit_status;

int selfcheck(const ptg::tools::SelfcheckOptions& o, const ptg::cli::ParsedArgs& args,
              const char* argv0) {
  if (!args.operands().empty()) {
    return usage_error("selfcheck: unexpected argument '" + args.operands()[0] + "'", "selfcheck");
  }
  ptg::graph::SelfCheckOptions options;
  options.executable = ptg::tools::self_executable(argv0);
  options.messages = static_cast<std::uint32_t>(args.value(o.messages));
  options.timeout = std::chrono::milliseconds(args.value(o.timeout_ms));
  options.domain = static_cast<std::uint32_t>(args.get(o.domain).value_or(0));
  if (args.has(o.echo)) {
    if (!args.has(o.topic) || !args.has(o.domain)) {
      return usage_error("selfcheck --echo needs --topic and --domain", "selfcheck");
    }
    return ptg::graph::run_selfcheck_echo(options.domain, args.value(o.topic), options.messages,
                                          options.timeout, std::cerr);
  }
  return ptg::graph::run_selfcheck(options, std::cout) == 0
             ? exit_status::kSuccess
             : exit_status::ptgraph::kSelfCheckFailed;
}

// Parses a command's arguments with its table: its page on --help, else the command's result.
template <class Options, class Command>
int dispatch(const Options& options, std::span<const std::string_view> args, Command command) {
  const auto parsed = options.table.parse(args);
  if (parsed.help_requested()) {
    std::cout << ptg::tools::command_page(options.table);
    return exit_status::kSuccess;
  }
  return command(options, parsed);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.empty()) return usage_error("missing command", "");
  const std::string command(args.front());
  const std::span<const std::string_view> rest(args.begin() + 1, args.end());
  const ptg::tools::CommandLine cli;
  try {
    if (command == "help") {
      std::cout << ptg::tools::manual(cli);
      return exit_status::kSuccess;
    }
    if (command.starts_with("-")) {
      const auto parsed = cli.program.table.parse(std::span(args));
      if (parsed.help_requested() || !parsed.has(cli.program.version)) {
        std::cout << ptg::tools::manual(cli);
        return exit_status::kSuccess;
      }
      std::cout << "ptgraph " << ptg::tools::kVersion << " (" << ptg::tools::kGitDescribe << ", "
                << ptg::tools::kBuildType << ")\n";
      return exit_status::kSuccess;
    }
    using namespace ptg::tools;  // NOLINT(google-build-using-namespace): the commands, below
    if (command == "selfcheck") {
      return dispatch(cli.selfcheck, rest, [&](const auto& o, const auto& parsed) {
        return selfcheck(o, parsed, argv[0]);
      });
    }
    if (command == "validate") return dispatch(cli.validate, rest, validate_command);
    if (command == "plan") return dispatch(cli.plan, rest, plan_command);
    if (command == "components") return dispatch(cli.components, rest, components_command);
    if (command == "dot") return dispatch(cli.dot, rest, dot_command);
    if (command == "schema") return dispatch(cli.schema, rest, schema_command);
    if (command == "run") return dispatch(cli.run, rest, run_command);
    if (command == "status") return dispatch(cli.status, rest, status_command);
    if (command == "deploy") return dispatch(cli.deploy, rest, deploy_command);
    if (command == "preflight") return dispatch(cli.preflight, rest, preflight_command);
    if (command == "spy") {
      if (rest.empty())
        return usage_error(
            "spy: missing verb (hosts, topics, echo, hz, bw, top, check, snapshot, record)", "");
      const std::string verb(rest.front());
      const std::span<const std::string_view> spy_args(rest.begin() + 1, rest.end());
      if (verb == "hosts") return dispatch(cli.spy_hosts, spy_args, spy_hosts_command);
      if (verb == "topics") return dispatch(cli.spy_topics, spy_args, spy_topics_command);
      if (verb == "echo") return dispatch(cli.spy_echo, spy_args, spy_echo_command);
      if (verb == "hz") return dispatch(cli.spy_hz, spy_args, spy_hz_command);
      if (verb == "bw") return dispatch(cli.spy_bw, spy_args, spy_bw_command);
      if (verb == "check") return dispatch(cli.spy_check, spy_args, spy_check_command);
      if (verb == "snapshot") return dispatch(cli.spy_snapshot, spy_args, spy_snapshot_command);
      if (verb == "record") return dispatch(cli.spy_record, spy_args, spy_record_command);
      if (verb == "top") return dispatch(cli.spy_top, spy_args, spy_top_command);
      return usage_error("spy: unknown verb '" + verb +
                             "' (hosts, topics, echo, hz, bw, top, check, snapshot, record)",
                         "");
    }
  } catch (const ptg::cli::UsageError& e) {
    return usage_error(e.what(), command.starts_with("-") ? "" : command);
  } catch (const std::exception& e) {
    std::cerr << "ptgraph: " << e.what() << "\n";
    return exit_status::ptgraph::kUnexpectedError;
  }
  std::vector<std::string> names;
  for (const auto* table : cli.commands()) names.push_back(table->info().command);
  const std::string near = ptg::cli::closest_name(command, names);
  return usage_error(
      "unknown command '" + command + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"),
      "");
}
