// `ptgraph run` and `ptgraph status`: the runtime's front end.
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/loader/inventory.hpp"
#include "graph/model/wire_names.hpp"
#include "graph/process/child_process.hpp"
#include "graph/runtime/host_runtime.hpp"
#include "graph/runtime/status_monitor.hpp"
#include "tools/cli/exit_codes.hpp"
#include "tools/ptgraph/graph_commands.hpp"
#include "tools/ptgraph/rig_access.hpp"
#include "tools/ptgraph/version.hpp"

namespace ptg::tools {

namespace {

namespace exit_status = cli::exit_status;

using Clock = std::chrono::steady_clock;

// Log lines and the live table on one terminal: on a TTY the table is redrawn in place below
// the log; otherwise log lines go to stderr and the table to stdout every `plain_every`.
class Console {
 public:
  explicit Console(bool table) : table_(table), tty_(isatty(STDOUT_FILENO) == 1) {}

  void log(const std::string& line) {
    const std::lock_guard lock(mutex_);
    if (tty_ && table_) {
      erase_table();
      std::fputs((line + "\n").c_str(), stdout);
      std::fputs(last_table_.c_str(), stdout);
      std::fflush(stdout);
    } else {
      std::fputs((line + "\n").c_str(), stderr);
    }
  }

  // `last`: the final table before stopping, printed whatever the period.
  void table(const std::string& text, bool last = false) {
    if (!table_ || text.empty()) return;
    const std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    if (tty_) {
      erase_table();
      last_table_ = text;
      std::fputs(text.c_str(), stdout);
      std::fflush(stdout);
    } else if (last || !last_plain_ || now - *last_plain_ >= std::chrono::seconds(5)) {
      last_plain_ = now;
      std::fputs(("--- status " + runtime::log_line("", "").substr(0, 12) + "\n" + text).c_str(),
                 stdout);
      std::fflush(stdout);
    }
  }

 private:
  void erase_table() {
    const auto lines = std::count(last_table_.begin(), last_table_.end(), '\n');
    if (lines > 0) std::fprintf(stdout, "\x1b[%ldF\x1b[J", static_cast<long>(lines));
  }

  bool table_;
  bool tty_;
  std::mutex mutex_;
  std::string last_table_;
  std::optional<Clock::time_point> last_plain_;
};

struct RunArgs {
  std::filesystem::path file;
  std::string host;
  bool local = false;
  bool simulated = false;
  double speed = 10;
  std::optional<std::int64_t> clock_origin;
  std::optional<double> duration_s;
  std::vector<std::string> interfaces;
  std::vector<std::string> peers;
  bool table = true;
  std::size_t threads = 0;
  std::filesystem::path inventory;
  bool runnable_only = false;
  std::filesystem::path report;  // --local: the last status of every host goes here
  std::string graph_hash;        // graph::graph_files_hash of the file run
};

}  // namespace

// --inventory: this host's address as the DDS interface, the other hosts' as unicast peers
// (`self` empty: an observer, every host a peer). False, with the errors printed, when the
// inventory is invalid or lacks a host of the graph.
std::string self_executable(const std::string& fallback) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? fallback : self.string();
}

bool apply_inventory(const std::filesystem::path& file, const graph::ResolvedGraph& g,
                     const std::string& self, std::vector<std::string>& interfaces,
                     std::vector<std::string>& peers) {
  files::Diagnostics d;
  const auto inventory = graph::load_inventory_file(file, d);
  for (const auto& host : g.hosts) {
    if (d.has_errors()) break;
    const auto it = inventory.hosts.find(host);
    if (it == inventory.hosts.end()) {
      d.error({file.string(), 0, 0}, "hosts." + host,
              "host '" + host + "' of graph " + g.name + " is not in the inventory",
              "add " + host + ": { address: IPv4 } under hosts:");
      continue;
    }
    (host == self ? interfaces : peers).push_back(it->second.address);
  }
  if (d.has_errors()) {
    std::cerr << d.format();
    return false;
  }
  return true;
}

// --loopback, then every --interface and --peer given, in their order.
void network_of(const NetworkOptions& options, const cli::ParsedArgs& args,
                std::vector<std::string>& interfaces, std::vector<std::string>& peers) {
  if (args.has(options.loopback)) {
    interfaces.emplace_back("127.0.0.1");
    peers.emplace_back("127.0.0.1");
  }
  for (auto& a : args.all(options.interfaces)) interfaces.push_back(std::move(a));
  for (auto& p : args.all(options.peers)) peers.push_back(std::move(p));
}

std::optional<graph::CheckedGraph> checked_graph(const std::filesystem::path& file,
                                                 const char* command, int& status) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    std::cerr << "ptgraph " << command << ": " << file.string()
              << (std::filesystem::exists(file, ec) ? ": not a regular file\n"
                                                    : ": no such file\n");
    status = exit_status::kUsage;
    return std::nullopt;
  }
  auto c = graph::check_graph_file(file, component::builtin_registry());
  std::cerr << c.diagnostics.format();
  if (c.diagnostics.has_errors()) {
    std::cerr << "ptgraph " << command << ": " << file.string() << " is invalid; nothing started\n";
    status = exit_status::ptgraph::kInvalidGraph;
    return std::nullopt;
  }
  return c;
}

namespace {

// Every contract-only component of the hosts to start, by name.
int refuse_not_runnable(const graph::ResolvedGraph& g, const std::string& host) {
  int refused = 0;
  for (const auto& comp : g.components) {
    if ((!host.empty() && comp.host != host) || comp.contract == nullptr ||
        comp.contract->runnable()) {
      continue;
    }
    std::cerr << "ptgraph run: cannot run components." << comp.name << " (" << comp.type
              << "): " << comp.contract->not_runnable_reason() << "\n";
    ++refused;
  }
  if (refused > 0) {
    std::cerr << "ptgraph run: " << refused
              << " component(s) not runnable in this build; nothing started\n";
  }
  return refused;
}

// --runnable-only: the graph without its contract-only components (each named on stderr), so
// that what is built runs while the rest is still being written. Their topics lose those
// endpoints; a topic nobody is left to use is dropped.
graph::ResolvedGraph runnable_part(const graph::ResolvedGraph& g, const std::string& host) {
  graph::ResolvedGraph out = g;
  out.components.clear();
  std::map<std::size_t, std::size_t> index;
  for (std::size_t i = 0; i < g.components.size(); ++i) {
    const auto& comp = g.components[i];
    if (comp.contract != nullptr && !comp.contract->runnable()) {
      if (host.empty() || comp.host == host) {
        std::cerr << "ptgraph run: left out components." << comp.name << " (" << comp.type
                  << "): " << comp.contract->not_runnable_reason() << "\n";
      }
      continue;
    }
    index[i] = out.components.size();
    out.components.push_back(comp);
  }
  out.topics.clear();
  for (const auto& [name, topic] : g.topics) {
    graph::Topic kept = topic;
    const auto remap = [&](std::vector<graph::Endpoint>& endpoints) {
      std::vector<graph::Endpoint> left;
      for (auto e : endpoints) {
        if (const auto it = index.find(e.component); it != index.end()) {
          e.component = it->second;
          left.push_back(e);
        }
      }
      endpoints = std::move(left);
    };
    remap(kept.writers);
    remap(kept.readers);
    if (!kept.writers.empty() || !kept.readers.empty()) out.topics.emplace(name, std::move(kept));
  }
  return out;
}

runtime::GraphClock clock_of(const RunArgs& a) {
  if (!a.simulated)
    return a.clock_origin ? runtime::GraphClock::wall(*a.clock_origin) : runtime::GraphClock();
  return runtime::GraphClock::simulated(a.speed, a.clock_origin.value_or(runtime::wall_now_ns()));
}

bool past(const std::optional<double>& duration_s, Clock::time_point start) {
  return duration_s && std::chrono::duration<double>(Clock::now() - start).count() >= *duration_s;
}

int run_host(const RunArgs& a, const graph::ResolvedGraph& g) {
  const StopSignals signals;
  Console console(a.table);
  runtime::HostOptions options;
  options.host = a.host;
  options.clock = clock_of(a);
  options.adopt_origin = !a.clock_origin;
  options.participant.interfaces = a.interfaces;
  options.participant.peers = a.peers;
  options.threads = a.threads;
  options.version = kGitDescribe;
  options.graph_hash = a.graph_hash;
  options.log = [&console](const std::string& line) { console.log(line); };
  std::optional<runtime::HostRuntime> host;
  try {
    host.emplace(g, options);
    host->start();
  } catch (const std::exception& e) {
    std::cerr << "ptgraph run: host " << a.host << ": " << e.what() << "\n";
    return exit_status::ptgraph::kRunFailed;
  }
  const runtime::StatusTableOptions view{.lost_after_ns = options.lost_after.count() * 1'000'000,
                                         .clock_limit_ms = g.max_clock_offset_ms};
  const auto start = Clock::now();
  int signal = 0;
  std::optional<std::string> displaced;
  while (signal == 0 && !past(a.duration_s, start) && !displaced) {
    signal = signals.wait(std::chrono::milliseconds(250));
    console.table(runtime::format_status_table(host->hosts(), runtime::wall_now_ns(), view));
    displaced = host->displaced();
  }
  console.table(runtime::format_status_table(host->hosts(), runtime::wall_now_ns(), view),
                /*last=*/true);
  console.log(runtime::log_line(
      a.host, displaced ? "stopping: another process runs this host"
              : signal != 0
                  ? std::string("stopping on ") + (signal == SIGINT ? "SIGINT" : "SIGTERM")
                  : "stopping: --duration reached"));
  // A component that ended failed (it could not start, or failed past its restarts) makes the
  // run a failure, so that scripts notice: exit 3, with the names.
  std::string failed;
  const auto final_status = host->status();  // a copy: the loop must not outlive it
  for (const auto& c : final_status.components()) {
    if (c.state() == msg::COMPONENT_FAILED)
      failed += (failed.empty() ? "" : ", ") + std::string(c.name().c_str());
  }
  host->stop();
  console.log(runtime::log_line(a.host, "stopped"));
  if (displaced) {
    std::cerr << "ptgraph run: " << *displaced << "\n";
    return exit_status::ptgraph::kRunFailed;
  }
  if (!failed.empty()) {
    console.log(runtime::log_line(a.host, "failed: " + failed));
    return exit_status::ptgraph::kRunFailed;
  }
  return exit_status::kSuccess;
}

// --local: one child process per host, this process watches them and prints the table.
int run_local(const RunArgs& a, const graph::ResolvedGraph& g) {
  const StopSignals signals;  // before any thread; children get the default mask back below
  Console console(a.table);
  // Every host gets the same origin, so that simulated cameras render the same instants: by
  // default the moment they are all up (each first listens for the hosts already running), so
  // that the run's first seconds of scenario are seen and --duration counts from there.
  const auto lead = std::chrono::duration_cast<std::chrono::nanoseconds>(
      runtime::HostOptions{}.join_window + std::chrono::milliseconds(500));
  const std::int64_t origin =
      a.clock_origin.value_or(runtime::wall_now_ns() + static_cast<std::int64_t>(lead.count()));
  std::vector<std::string> common = {"--loopback", "--no-table", "--clock-origin",
                                     std::to_string(origin)};
  if (a.simulated) {
    common.insert(common.end(), {"--clock", "sim", "--speed", std::to_string(a.speed)});
  }
  if (a.runnable_only) common.emplace_back("--runnable-only");
  const std::string self = self_executable();
  std::vector<std::pair<std::string, graph::ChildProcess>> children;
  for (const auto& host : g.hosts) {
    std::vector<std::string> args = {"run", a.file.string(), "--host", host};
    args.insert(args.end(), common.begin(), common.end());
    children.emplace_back(
        host, graph::ChildProcess({.executable = self, .args = args, .output = std::nullopt}));
    console.log(runtime::log_line("local", "started host " + host + " (pid " +
                                               std::to_string(children.back().second.pid()) + ")"));
  }
  dds::ParticipantConfig config = dds::loopback_config(static_cast<std::uint32_t>(g.domain),
                                                       "ptgraph/" + g.name + "/local-supervisor");
  config.user_data = graph::participant_user_data(
      {g.name, "", static_cast<std::uint32_t>(getpid()), graph::ParticipantRole::kStatus});
  dds::Participant participant(config);
  runtime::StatusMonitor monitor(participant, g.name, "", std::chrono::milliseconds(1500));
  const runtime::StatusTableOptions view{.lost_after_ns = monitor.lost_after_ns(),
                                         .clock_limit_ms = g.max_clock_offset_ms};
  auto full = view;
  full.view = runtime::StatusView::kFull;
  const auto start = Clock::now() + (a.clock_origin ? std::chrono::nanoseconds(0) : lead);
  int signal = 0;
  int failed = 0;
  while (signal == 0 && !past(a.duration_s, start)) {
    signal = signals.wait(std::chrono::milliseconds(250));
    console.table(runtime::format_status_table(monitor.snapshots(), runtime::wall_now_ns(), view));
    for (auto& [host, child] : children) {
      if (const auto status = child.wait_for(std::chrono::milliseconds(0))) {
        console.log(runtime::log_line(
            "local", "host " + host + " exited with status " + std::to_string(*status)));
        failed += *status != 0 ? 1 : 0;
        signal = signal == 0 ? -1 : signal;  // one host gone: stop the others
      }
    }
  }
  console.table(runtime::format_status_table(monitor.snapshots(), runtime::wall_now_ns(), view),
                /*last=*/true);
  if (!a.report.empty()) {
    // Per-component timings, rates, drops and skipped ticks of the whole run, for the report.
    std::error_code report_error;
    std::filesystem::create_directories(a.report, report_error);
    const auto now = runtime::wall_now_ns();
    std::ofstream(a.report / "status.txt")
        << runtime::format_status_table(monitor.snapshots(), now, full);
    std::ofstream json(a.report / "status.json");
    json << runtime::format_status_json(monitor.snapshots(), now, full);
    if (!json)
      console.log(
          runtime::log_line("local", "cannot write " + (a.report / "status.json").string()));
  }
  console.log(runtime::log_line("local", "stopping every host"));
  for (auto& [host, child] : children) child.terminate();
  for (auto& [host, child] : children) {
    const auto status = child.wait_for(std::chrono::seconds(3));
    if (!status) {
      console.log(runtime::log_line("local", "host " + host + " did not stop within 3 s"));
      ++failed;
    } else if (*status != 0) {
      ++failed;
    }
  }
  return failed == 0 ? exit_status::kSuccess : exit_status::ptgraph::kRunFailed;
}

}  // namespace

int run_command(const RunOptions& options, const cli::ParsedArgs& args) {
  const auto usage = [](const std::string& what) { return usage_error("run: " + what, "run"); };
  const auto& operands = args.operands();
  if (operands.empty()) return usage("missing graph FILE");
  if (operands.size() > 1) return usage("unexpected argument '" + operands[1] + "'");
  RunArgs a;
  a.file = std::filesystem::path(operands[0]);
  a.host = args.get(options.host).value_or("");
  a.local = args.has(options.local);
  a.simulated = args.value(options.clock) == "sim";
  a.speed = args.value(options.speed);
  a.clock_origin = args.get(options.clock_origin);
  a.duration_s = args.get(options.duration);
  network_of(options.network, args, a.interfaces, a.peers);
  a.table = !args.has(options.no_table);
  a.threads = static_cast<std::size_t>(args.get(options.threads).value_or(0));
  a.inventory = args.get(options.network.inventory).value_or("");
  a.runnable_only = args.has(options.runnable_only);
  a.report = args.get(options.report).value_or("");
  if (a.host.empty() == !a.local) return usage("give either --host NAME or --local");
  int status = exit_status::kSuccess;
  const auto c = checked_graph(a.file, "run", status);
  if (!c) return status;
  a.graph_hash = c->files_hash;
  if (!a.host.empty() &&
      std::find(c->graph.hosts.begin(), c->graph.hosts.end(), a.host) == c->graph.hosts.end()) {
    std::string hosts;
    for (const auto& h : c->graph.hosts) hosts += " " + h;
    std::cerr << "ptgraph run: host '" << a.host << "' is not in the graph's hosts:" << hosts
              << "\n";
    return exit_status::kUsage;
  }
  const graph::ResolvedGraph g = a.runnable_only ? runnable_part(c->graph, a.host) : c->graph;
  if (refuse_not_runnable(g, a.host) > 0) return exit_status::ptgraph::kNotRunnable;
  if (!a.inventory.empty()) {
    if (a.local) return usage("--inventory is for --host; --local runs on loopback");
    if (!apply_inventory(a.inventory, g, a.host, a.interfaces, a.peers)) {
      return exit_status::ptgraph::kInvalidGraph;
    }
  }
  return a.local ? run_local(a, g) : run_host(a, g);
}

int status_command(const StatusOptions& options, const cli::ParsedArgs& args) {
  std::vector<std::string> interfaces;
  std::vector<std::string> peers;
  network_of(options.network, args, interfaces, peers);
  const bool json = args.has(options.json);
  const bool watch = args.has(options.watch);
  const double wait_s = args.value(options.wait);
  const std::filesystem::path inventory = args.get(options.network.inventory).value_or("");
  if (args.operands().size() != 1) return usage_error("status: expected one graph FILE", "status");
  int status = exit_status::kSuccess;
  const auto c = checked_graph(std::filesystem::path(args.operands()[0]), "status", status);
  if (!c) return status;
  if (!inventory.empty() && !apply_inventory(inventory, c->graph, "", interfaces, peers)) {
    return exit_status::ptgraph::kInvalidGraph;
  }
  const StopSignals signals;
  dds::ParticipantConfig config;
  config.domain = static_cast<std::uint32_t>(c->graph.domain);
  config.name = "ptgraph/" + c->graph.name + "/status";
  config.user_data = graph::participant_user_data(
      {c->graph.name, "", static_cast<std::uint32_t>(getpid()), graph::ParticipantRole::kStatus});
  config.interfaces = interfaces;
  config.peers = peers;
  dds::Participant participant(config);
  runtime::StatusMonitor monitor(participant, c->graph.name, "", std::chrono::milliseconds(1500));
  const std::string view = args.value(options.view);
  const runtime::StatusTableOptions table{.lost_after_ns = monitor.lost_after_ns(),
                                          .clock_limit_ms = c->graph.max_clock_offset_ms,
                                          .view = view == "full" ? runtime::StatusView::kFull
                                                  : view == "summary"
                                                      ? runtime::StatusView::kSummary
                                                      : runtime::StatusView::kAuto};
  const auto report = [&] {
    const auto hosts = monitor.snapshots();
    const auto now = runtime::wall_now_ns();
    std::vector<std::string> silent;
    for (const auto& h : c->graph.hosts) {
      const bool heard = std::any_of(hosts.begin(), hosts.end(), [&](const auto& s) {
        return s.status.host() == h && now - s.received_ns <= monitor.lost_after_ns();
      });
      if (!heard) silent.push_back(h);
    }
    if (json) {
      std::cout << runtime::format_status_json(hosts, now, table);
    } else {
      std::cout << runtime::format_status_table(hosts, now, table);
      for (const auto& h : silent) std::cout << h << ": no status received\n";
    }
    std::cout << std::flush;
    return silent.empty();
  };
  const auto start = Clock::now();
  while (!past(wait_s, start)) {
    if (signals.wait(std::chrono::milliseconds(100)) != 0) return exit_status::kSuccess;
  }
  bool all_up = report();
  while (watch && signals.wait(std::chrono::milliseconds(1000)) == 0) {
    if (!json) std::cout << "\n";
    all_up = report();
  }
  return all_up ? exit_status::kSuccess : exit_status::ptgraph::kHostSilent;
}

}  // namespace ptg::tools
