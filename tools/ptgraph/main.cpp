// ptgraph: the command-line front end of the dataflow graph.
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "graph/selfcheck/selfcheck.hpp"
#include "tools/ptgraph/graph_commands.hpp"
#include "tools/ptgraph/version.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;

constexpr std::string_view kHelp = R"(NAME
    ptgraph - run and check ptgraph dataflow graphs

SYNOPSIS
    ptgraph --version
    ptgraph --help
    ptgraph validate FILE
    ptgraph plan FILE [--json]
    ptgraph components [--markdown]
    ptgraph dot FILE [--svg] [-o OUT]
    ptgraph schema
    ptgraph run FILE (--host NAME | --local) [--duration S] [--clock wall|sim] [--speed X]
                [--clock-origin NS] [--inventory FILE] [--interface ADDR]... [--peer ADDR]...
                [--loopback] [--threads N] [--no-table] [--runnable-only] [--report DIR]
    ptgraph status FILE [--json] [--watch] [--wait S] [--inventory FILE] [--interface ADDR]...
                [--peer ADDR]...
    ptgraph selfcheck [--messages N] [--timeout-ms MS] [--domain D]

DESCRIPTION
    ptgraph tracks people and robots with many cameras on several computers: typed components
    exchange IDL messages over DDS, and a YAML graph file places each component on a host.

    This build checks, plans, draws and runs graph files. Runnable components: the simulator
    (sim.*), recording and playback (sink.record, source.replay), real data (source.pcd,
    source.images, source.openni2), the people detectors (detector.*, fusion.users), the ToF
    propagator (tof.propagator), the robot's marker (marker.tag_detector, marker.fusion), the
    tracker and the flow counter (tracker.people, counter.flow), live scores (eval.tracks) and
    utilities (util.*). Components not built yet (safety.distance) are registered for their
    contracts: their graphs validate and plan, `run` refuses them by name and `run
    --runnable-only` leaves them out (`ptgraph components` says which).

COMMANDS
    validate FILE
        Loads FILE (with its include: files and replicate: blocks), checks it against the
        registered component contracts, and plans its placement. Every error and warning is
        printed as FILE:LINE:COLUMN: error: KEY: MESSAGE, with a hint. Checks: top-level keys,
        component types, params (unknown, mistyped, out of range, not among the choices,
        missing), ports (unknown, required input unconnected), topics (two writers where one
        is allowed, two types), hosts (undeclared, missing), duplicate names, include cycles,
        cycles without a feedback edge, QoS a reader asks but its writer does not offer,
        forbidden types crossing hosts (lan.forbid), and the LAN budget (lan.budget_mbps).
        Warnings: topics nobody reads or nobody writes.

    plan FILE [--json]
        The placement: each host's components; each topic's type, transport (in-process or
        LAN), estimated Mbit/s and route; the LAN traffic per host pair against the budget.
        Diagnostics go to stderr. --json prints the plan as JSON for scripts.

    dot FILE [--svg] [-o OUT]
        The graph as a Graphviz picture: one box per host, a node per component (yellow: not
        runnable in this build), an edge per writer -> reader labelled with the topic, its type
        and estimated Mbit/s. Edges crossing the LAN are blue; forbidden crossings red. Prints
        DOT; --svg renders SVG with Graphviz's dot (apt-get install graphviz). Writes to OUT
        with -o. An invalid graph is drawn too, and the exit status is 2.

    schema
        Prints a JSON Schema (2020-12) of graph files, generated from the registered
        components: with it, an editor's YAML language server completes and checks component
        types, params (type, range, choices) and ports. Put it next to your graphs and add
        `# yaml-language-server: $schema=graph.schema.json` as a graph's first line. What ties
        values together (declared hosts, one writer per topic, cycles, includes, LAN traffic)
        only `ptgraph validate` checks.

    run FILE (--host NAME | --local)
        Checks FILE like validate (an invalid graph starts nothing, exit 2), then runs it.
        --host NAME starts the components placed on NAME in this process: each on its own
        strand (never two of its callbacks at once) over a thread pool sized to the cores;
        readers on this host get each message in process, readers on other hosts over Fast
        DDS (UDP). A heavy type (lan.forbid) is never bound to a participant that reaches the
        LAN, even when validation was skipped. Publishes this host's status at 1 Hz and
        heartbeats at 4 Hz, logs every other host's joining, loss (within 2 s), return and
        restart, and prints the live table of all hosts: in place on a terminal, every 5 s
        otherwise. A component that throws is marked failed and isolated; with restart:
        on-failure it is rebuilt after a backoff (0.5 s, doubling, at most 30 s). SIGINT or
        SIGTERM stops within about 2 s: queued messages are handled, components' stop() runs
        (sinks flush), then DDS closes.
        --local starts every host of FILE as a child process of this machine (on loopback),
        prints their table, and stops them all on SIGINT, SIGTERM, --duration, or when one
        exits.

        --duration S       stop after S seconds
        --clock wall|sim   the graph clock (default wall). sim runs --speed X times faster
                           than real time (default 10); timers tick faster and every stamp
                           is the tick's own graph time, consistent across --local hosts
        --report DIR       with --local: write the last status of every host (per-component
                           CPU time, message rates, drops, skipped ticks) to DIR/status.txt
                           and DIR/status.json when the run ends
        --runnable-only    leave out the components this build cannot run yet (each named
                           on stderr) instead of refusing to start; their topics keep only
                           the endpoints that run
        --clock-origin NS  when the run started, in ns since the epoch: give every host of a
                           rig the same value so that their simulated cameras render the
                           same scenario instants and sim clocks agree (--local does this)
        --inventory FILE   the rig's host inventory (deploy/inventory.yaml: hosts: NAME:
                           { address: IPv4 }): this host's address as the interface, the
                           others' as unicast discovery peers; a host of the graph missing
                           from it is an error (exit 2)
        --interface ADDR   an IPv4 address of this host's LAN interface (repeatable; default
                           every interface)
        --peer ADDR        unicast discovery peer (repeatable; default multicast discovery)
        --loopback         --interface 127.0.0.1 --peer 127.0.0.1: hosts on this machine only
        --threads N        worker threads (default one per core)
        --no-table         log lines only

    status FILE [--json] [--watch]
        Listens on FILE's DDS domain for --wait seconds (default 2.5) and prints the status of
        every host of the graph that is running: its clock offset to the master, CPU, memory,
        each component's state, CPU time, errors and restarts, each port's messages/s, bytes/s,
        drops and receive latency p50/p99; and names the hosts it did not hear from. --json
        prints the same as JSON for scripts; --watch keeps printing every second until
        SIGINT. Takes --inventory (every host a peer), --interface, --peer and --loopback
        like run. Exit 0 when every host of the graph is up, 3 when one is silent.

    components [--markdown]
        Every registered component type with its ports, params (type, default, unit, range or
        choices) and whether it is runnable in this build.

    selfcheck
        Starts a second ptgraph process, sends it N Heartbeat messages over DDS (shared-memory
        transport, as between two processes of one host), and checks that each echo comes back
        with the same counter and send time, from the other process. Prints the round-trip
        time. Touches no network interface.

        --messages N     messages to send (default 20, 1..100000)
        --timeout-ms MS  for discovery and for the echoes (default 10000)
        --domain D       DDS domain id, 1..232 (default: 100 + pid % 100)

OPTIONS
    --version   print the version, the git revision and the build type
    --help      print this page

EXIT STATUS
    0   success; for validate and plan: the graph is valid (warnings allowed)
    1   usage error (unknown option, missing or unreadable FILE) or a failed self-check
    2   the graph (or the --inventory) is invalid: the errors are on stderr; for run also:
        a component of the hosts to start is not runnable in this build (named on stderr)
    3   run: a host could not start (the reason on stderr), a component ended failed (could
        not start, or failed past its restarts; named on stderr), or a --local host failed;
        status: a host of the graph sent no status

ENVIRONMENT
    FASTRTPS_DEFAULT_PROFILES_FILE   Fast DDS XML profiles; ptgraph sets every QoS it relies on
                                     in code, so profiles are not needed.

SEE ALSO
    README.md, ../shared/DESIGN.md
)";

std::optional<std::uint64_t> parse_uint(std::string_view s) {
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

using ptg::tools::usage_error;

std::string self_executable(const char* argv0) {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

int selfcheck(const std::vector<std::string_view>& args, const char* argv0) {
  ptg::graph::SelfCheckOptions options;
  options.executable = self_executable(argv0);
  bool echo = false;
  std::string topic;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto arg = args[i];
    auto value = [&](std::uint64_t lo, std::uint64_t hi) -> std::optional<std::uint64_t> {
      if (i + 1 >= args.size()) return std::nullopt;
      auto v = parse_uint(args[++i]);
      if (!v || *v < lo || *v > hi) return std::nullopt;
      return v;
    };
    if (arg == "--echo") {
      echo = true;
    } else if (arg == "--topic" && i + 1 < args.size()) {
      topic = std::string(args[++i]);
    } else if (arg == "--messages") {
      auto v = value(1, 100000);
      if (!v) return usage_error("--messages expects a number in 1..100000");
      options.messages = static_cast<std::uint32_t>(*v);
    } else if (arg == "--timeout-ms") {
      auto v = value(100, 600000);
      if (!v) return usage_error("--timeout-ms expects milliseconds in 100..600000");
      options.timeout = std::chrono::milliseconds(*v);
    } else if (arg == "--domain") {
      auto v = value(1, 232);
      if (!v) return usage_error("--domain expects a DDS domain id in 1..232");
      options.domain = static_cast<std::uint32_t>(*v);
    } else {
      return usage_error("selfcheck: unknown option '" + std::string(arg) + "'");
    }
  }
  if (echo) {
    if (topic.empty() || options.domain == 0) {
      return usage_error("selfcheck --echo needs --topic and --domain");
    }
    return ptg::graph::run_selfcheck_echo(options.domain, topic, options.messages, options.timeout,
                                          std::cerr);
  }
  return ptg::graph::run_selfcheck(options, std::cout) == 0 ? kExitOk : kExitFailed;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.empty()) return usage_error("missing command");
  const auto command = args.front();
  const std::vector<std::string_view> rest(args.begin() + 1, args.end());
  try {
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kHelp;
      return kExitOk;
    }
    if (command == "--version") {
      std::cout << "ptgraph " << ptg::tools::kVersion << " (" << ptg::tools::kGitDescribe << ", "
                << ptg::tools::kBuildType << ")\n";
      return kExitOk;
    }
    if (command == "selfcheck") return selfcheck(rest, argv[0]);
    if (command == "validate") return ptg::tools::validate_command(rest);
    if (command == "plan") return ptg::tools::plan_command(rest);
    if (command == "components") return ptg::tools::components_command(rest);
    if (command == "dot") return ptg::tools::dot_command(rest);
    if (command == "schema") return ptg::tools::schema_command(rest);
    if (command == "run") return ptg::tools::run_command(rest);
    if (command == "status") return ptg::tools::status_command(rest);
  } catch (const std::exception& e) {
    std::cerr << "ptgraph: " << e.what() << "\n";
    return kExitFailed;
  }
  return usage_error("unknown command '" + std::string(command) + "'");
}
