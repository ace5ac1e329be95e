#include "tools/ptgraph/deploy_commands.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <regex>
#include <system_error>

#include "graph/deploy/ansible.hpp"
#include "graph/deploy/deploy_plan.hpp"
#include "graph/deploy/preflight.hpp"
#include "graph/loader/inventory.hpp"
#include "graph/process/child_process.hpp"
#include "tools/cli/exit_codes.hpp"
#include "tools/ptgraph/graph_commands.hpp"
#include "tools/ptgraph/rig_access.hpp"
#include "tools/ptgraph/version.hpp"

namespace ptg::tools {
namespace fs = std::filesystem;
namespace exit_status = cli::exit_status;

namespace {

// ptgraph_VERSION_ARCH.deb, as tools/package names it: VERSION; "" for another name.
std::string version_of_package(const fs::path& deb) {
  const std::string name = deb.filename().string();
  if (!name.starts_with("ptgraph_") || !name.ends_with(".deb")) return {};
  const auto first = name.find('_');
  const auto second = name.find('_', first + 1);
  if (second == std::string::npos) return {};
  return name.substr(first + 1, second - first - 1);
}

// Writes every file or none: into DIR.new, then swapped with DIR.
bool write_files(const fs::path& dir,
                 const std::vector<std::pair<std::string, std::string>>& files) {
  std::error_code ec;
  const fs::path staging = dir.string() + ".new";
  fs::remove_all(staging, ec);
  for (const auto& [name, text] : files) {
    const auto path = staging / name;
    fs::create_directories(path.parent_path(), ec);
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) {
      std::cerr << "ptgraph deploy: cannot write " << path.string() << "\n";
      fs::remove_all(staging, ec);
      return false;
    }
  }
  fs::remove_all(dir, ec);
  fs::rename(staging, dir, ec);
  if (ec) {
    std::cerr << "ptgraph deploy: cannot move " << staging.string() << " to " << dir.string()
              << ": " << ec.message() << "\n";
    return false;
  }
  return true;
}

constexpr std::array<std::string_view, 9> kVerbs = {"plan",   "push",    "up",   "down", "restart",
                                                    "status", "rollout", "logs", "check"};

// The verbs that take a HOST operand: all of them but plan, status and rollout (logs needs it).
bool takes_host(std::string_view verb) {
  return verb != "plan" && verb != "status" && verb != "rollout";
}

int wait_for_exit(graph::ChildProcess& child) {
  std::optional<int> rc;
  while (!(rc = child.wait_for(std::chrono::hours(1)))) {
  }
  return *rc;
}

// ansible-playbook DIR/VERB.yml [--limit HOST] [-e ...], with DIR's ansible.cfg; its output
// goes to this terminal. The exit status of ansible-playbook (127 when it is not installed).
int run_playbook(const fs::path& dir, const std::string& verb, const std::string& host,
                 const std::vector<std::string>& extra,
                 const std::optional<fs::path>& log = std::nullopt) {
  const auto ansible = graph::find_on_path("ansible-playbook");
  if (!ansible) {
    std::cerr << "ptgraph deploy " << verb
              << ": ansible-playbook not found (apt-get install ansible-core); the playbooks "
                 "are in "
              << dir.string() << "/\n";
    return 127;
  }
  const fs::path abs = fs::absolute(dir).lexically_normal();
  std::vector<std::string> args = {"-i", (abs / "inventory.yml").string(),
                                   (abs / (verb + ".yml")).string()};
  if (!host.empty()) args.insert(args.end(), {"--limit", host});
  args.insert(args.end(), extra.begin(), extra.end());
  std::cerr << "ptgraph: ansible-playbook";
  for (const auto& a : args) std::cerr << " " << a;
  std::cerr << (log ? " (its output in " + log->string() + ")" : "") << "\n";
  graph::ChildProcess playbook(
      {.executable = ansible->string(),
       .args = args,
       .output = log,
       .environment = {"ANSIBLE_CONFIG=" + (abs / "ansible.cfg").string()}});
  return wait_for_exit(playbook);
}

// What deploy and preflight share: the graph checked, the inventory read, the plan made, the
// Ansible files written to `out`.
struct Prepared {
  deploy::DeployPlan plan;
  deploy::AnsibleSettings settings;
  fs::path out;
  graph::ResolvedGraph graph;
  graph::Plan graph_plan;
};

struct PrepareInputs {
  std::string who;  // "deploy" or "preflight", for messages
  fs::path graph_file;
  fs::path inventory_file;
  std::optional<fs::path> package;
  std::optional<fs::path> out;
  std::vector<std::string> interfaces;
  int healthy_within_s = 30;
  std::string command;  // the command line, for the files' headers
  std::string host;     // a HOST operand to check; "" for none
};

// kSuccess with `prepared` filled, or the exit status after saying why.
int prepare(const PrepareInputs& in, Prepared& prepared) {
  int status = exit_status::kSuccess;
  const auto checked = checked_graph(in.graph_file, in.who.c_str(), status);
  if (!checked) return status;
  graph::Diagnostics diagnostics;
  const auto inventory = graph::load_inventory_file(in.inventory_file, diagnostics);
  std::string version = kPackageVersion;
  std::string package;
  std::uintmax_t package_bytes = 0;
  if (in.package) {
    std::error_code ec;
    if (!fs::is_regular_file(*in.package, ec)) {
      std::cerr << "ptgraph " << in.who << ": --package " << in.package->string()
                << ": no such file\n";
      return exit_status::kUsage;
    }
    version = version_of_package(*in.package);
    if (version.empty()) {
      std::cerr << "ptgraph " << in.who << ": --package " << in.package->string()
                << ": expected a file named ptgraph_VERSION_ARCH.deb (tools/package)\n";
      return exit_status::kUsage;
    }
    package = fs::absolute(*in.package).lexically_normal().string();
    package_bytes = fs::file_size(*in.package, ec);
  }
  auto& plan = prepared.plan;
  if (!diagnostics.has_errors()) {
    plan = deploy::plan_deploy(checked->document, checked->graph, inventory, in.inventory_file,
                               fs::current_path(), version, diagnostics);
  }
  std::cerr << diagnostics.format();
  if (diagnostics.has_errors()) {
    std::cerr << "ptgraph " << in.who << ": nothing written, no host touched\n";
    return exit_status::ptgraph::kInvalidGraph;
  }
  if (!in.host.empty() && std::none_of(plan.hosts.begin(), plan.hosts.end(),
                                       [&](const auto& h) { return h.name == in.host; })) {
    std::string names;
    for (const auto& h : plan.hosts) names += (names.empty() ? "" : ", ") + h.name;
    std::cerr << "ptgraph " << in.who << ": '" << in.host << "' is not a host of graph "
              << plan.graph << " (its hosts: " << names << "); no host touched\n";
    return exit_status::kUsage;
  }
  prepared.out = in.out.value_or(fs::path("deploy-" + plan.graph));
  auto& settings = prepared.settings;
  settings.base = fs::current_path().string();
  settings.inventory_file = fs::absolute(in.inventory_file).lexically_normal().string();
  settings.package = package;
  settings.package_bytes = package_bytes;
  settings.ptgraph = self_executable();
  for (const auto& address : in.interfaces) {
    settings.network.insert(settings.network.end(), {"--interface", address});
  }
  settings.healthy_within_s = in.healthy_within_s;
  settings.command = in.command;
  if (!write_files(prepared.out, deploy::ansible_files(plan, settings))) {
    return exit_status::kUsage;
  }
  prepared.graph = checked->graph;
  prepared.graph_plan = checked->plan;
  return exit_status::kSuccess;
}

}  // namespace

int deploy_command(const DeployOptions& o, const cli::ParsedArgs& args) {
  const auto& ops = args.operands();
  if (ops.empty()) return usage_error("deploy: missing GRAPH", "deploy");
  if (ops.size() < 2) {
    return usage_error(
        "deploy: missing VERB (plan, push, up, down, restart, status, rollout, logs, check)",
        "deploy");
  }
  const std::string& verb = ops[1];
  if (std::find(kVerbs.begin(), kVerbs.end(), verb) == kVerbs.end()) {
    return usage_error("deploy: unknown verb '" + verb +
                           "' (expected plan, push, up, down, restart, status, rollout, logs "
                           "or check)",
                       "deploy");
  }
  const std::string host = ops.size() > 2 ? ops[2] : "";
  if (!host.empty() && !takes_host(verb)) {
    return usage_error(
        "deploy " + verb + ": unexpected argument '" + host + "' (" + verb + " acts on every host)",
        "deploy");
  }
  if (verb == "logs" && host.empty()) return usage_error("deploy logs: missing HOST", "deploy");
  if (ops.size() > 3) return usage_error("deploy: unexpected argument '" + ops[3] + "'", "deploy");

  PrepareInputs in;
  in.who = "deploy";
  in.graph_file = ops[0];
  in.inventory_file = *args.get(o.inventory);
  in.package = args.get(o.package);
  in.out = args.get(o.out);
  in.interfaces = args.all(o.interfaces);
  in.healthy_within_s = static_cast<int>(args.value(o.healthy_within));
  in.host = host;
  in.command = "ptgraph deploy " + ops[0] + " --inventory " + in.inventory_file.string() +
               (in.out ? " -o " + in.out->string() : "") +
               (in.package ? " --package " + in.package->string() : "") + " " + verb;
  Prepared prepared;
  if (const int status = prepare(in, prepared); status != exit_status::kSuccess) return status;
  const auto& plan = prepared.plan;
  const auto& out = prepared.out;

  if (verb == "plan") {
    std::cout << deploy::format_plan(plan, args.has(o.json));
    if (!args.has(o.json)) {
      std::cout << "\nwrote " << out.string() << "/: ansible.cfg, inventory.yml, check.yml, "
                << "push.yml, up.yml, down.yml, restart.yml, rollout.yml, logs.yml, preflight.yml "
                << "(cd " << out.string() << " && ansible-playbook push.yml)\n";
    }
    return exit_status::kSuccess;
  }
  if (verb == "status") {
    // From an operator's machine on a loaded rig, discovering every host and hearing one status
    // from each takes longer than status's 2.5 s default (seen on the deploy test's hosts).
    std::vector<std::string> status_args = {
        "status", in.graph_file.string(), "--inventory", in.inventory_file.string(), "--wait", "5"};
    const auto& network = prepared.settings.network;
    status_args.insert(status_args.end(), network.begin(), network.end());
    graph::ChildProcess child(
        {.executable = prepared.settings.ptgraph, .args = status_args, .output = std::nullopt});
    return wait_for_exit(child);
  }

  std::vector<std::string> extra;
  if (verb == "logs") extra = {"-e", "ptgraph_lines=" + std::to_string(args.value(o.lines))};
  const fs::path log_file = out / "logs" / (host + ".log");
  std::error_code ec;
  if (verb == "logs") fs::remove(log_file, ec);
  const int rc = run_playbook(out, verb, host, extra);
  if (rc == 127) return exit_status::kUsage;
  if (rc != 0) {
    std::cerr << "ptgraph deploy " << verb << ": ansible-playbook failed (exit " << rc
              << "); the lines above name the host and the task. "
              << (verb == "rollout"
                      ? "Every host the rollout changed is back on what it ran."
                      : "When a check failed (the play 'check every host'), no host changed.")
              << "\n";
    return exit_status::ptgraph::kDeployFailed;
  }
  if (verb == "logs") {
    std::ifstream log(log_file);
    if (!log) {
      std::cerr << "ptgraph deploy logs: " << log_file.string() << " was not written\n";
      return exit_status::ptgraph::kDeployFailed;
    }
    std::cout << log.rdbuf();
  }
  return exit_status::kSuccess;
}

namespace {

// The last clock offset each host reported while `status --watch --json` listened.
std::map<std::string, double> clock_offsets(const fs::path& status_log) {
  std::ifstream in(status_log);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  static const std::regex kHost(
      R"re("host": "([^"]+)", "graph": "[^"]*", "up": true, "age_s": [^,]+, "clock_offset_ms": (-?[0-9.eE+-]+))re");
  std::map<std::string, double> offsets;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kHost);
       it != std::sregex_iterator(); ++it) {
    offsets[(*it)[1]] = std::stod((*it)[2]);
  }
  return offsets;
}

// fatal: [HOST]: UNREACHABLE! => {..., "msg": "WHY", ...} lines of Ansible's output: HOST -> WHY.
std::map<std::string, std::string> unreachable_reasons(const fs::path& ansible_log) {
  std::ifstream in(ansible_log);
  static const std::regex kLine(
      R"re(^fatal: \[([^\]]+)\]: UNREACHABLE! => .*"msg": "((?:[^"\\]|\\.)*)")re");
  std::map<std::string, std::string> reasons;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_search(line, m, kLine)) continue;
    std::string why;
    const std::string escaped = m[2];
    for (std::size_t i = 0; i < escaped.size(); ++i) {
      if (escaped[i] != '\\' || i + 1 == escaped.size()) {
        why += escaped[i];
        continue;
      }
      const char next = escaped[++i];  // JSON escapes: \" \\ kept, \r \n dropped
      if (next != 'r' && next != 'n') why += next;
    }
    reasons[m[1]] = why;
  }
  return reasons;
}

// The probe graph with every probe at its edge's message size: a first version without payload
// tells, through the planner, what a probe message weighs with none.
bool write_probe_graph(const Prepared& prepared, const std::vector<deploy::ProbeEdge>& edges,
                       deploy::ProbeSettings& settings, const fs::path& file) {
  std::ofstream(file) << deploy::probe_graph_yaml(prepared.graph, edges, settings);
  int status = exit_status::kSuccess;
  const auto bare = checked_graph(file, "preflight", status);
  if (!bare) return false;
  for (const auto& e : edges) {
    for (const auto& t : bare->plan.topics) {
      if (t.topic != "preflight/" + e.source) continue;
      settings.payload_bytes[e.source] =
          std::max<std::int64_t>(0, std::llround(e.bytes_per_message - t.bytes_per_message));
    }
  }
  std::ofstream(file) << deploy::probe_graph_yaml(prepared.graph, edges, settings);
  return checked_graph(file, "preflight", status).has_value();
}

}  // namespace

int preflight_command(const PreflightOptions& o, const cli::ParsedArgs& args) {
  const auto& ops = args.operands();
  if (ops.empty()) return usage_error("preflight: missing GRAPH", "preflight");
  if (ops.size() > 1) {
    return usage_error("preflight: unexpected argument '" + ops[1] + "'", "preflight");
  }
  PrepareInputs in;
  in.who = "preflight";
  in.graph_file = ops[0];
  in.inventory_file = *args.get(o.inventory);
  in.package = args.get(o.package);
  in.out = args.get(o.out);
  in.interfaces = args.all(o.interfaces);
  in.command = "ptgraph preflight " + ops[0] + " --inventory " + in.inventory_file.string();
  Prepared prepared;
  if (const int status = prepare(in, prepared); status != exit_status::kSuccess) return status;

  const auto edges = deploy::lan_edges(prepared.graph, prepared.graph_plan);
  deploy::ProbeSettings settings;
  settings.rate_factor = args.value(o.rate_factor);
  settings.seconds = args.value(o.seconds);
  settings.report_dir = "/tmp/ptgraph-preflight/reports";
  const fs::path dir = prepared.out / "preflight";
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe_file = dir / "probe.yaml";
  if (!write_probe_graph(prepared, edges, settings, probe_file)) {
    std::cerr << "ptgraph preflight: the probe graph " << probe_file.string()
              << " is not valid (a bug: please report it with that file)\n";
    return exit_status::ptgraph::kUnexpectedError;
  }
  std::cerr << "ptgraph preflight: " << prepared.plan.hosts.size() << " hosts, " << edges.size()
            << " LAN edges, each probed " << settings.seconds << " s at " << settings.rate_factor
            << "x its planned rate\n";

  // The clock offsets the probe run's runtimes measure, heard from here while it runs.
  std::vector<std::string> status_args = {"status",      probe_file.string(),
                                          "--inventory", in.inventory_file.string(),
                                          "--watch",     "--json"};
  const auto& network = prepared.settings.network;
  status_args.insert(status_args.end(), network.begin(), network.end());
  const fs::path status_log = dir / "status.jsonl";
  graph::ChildProcess watcher(
      {.executable = prepared.settings.ptgraph, .args = status_args, .output = status_log});
  const double duration_s = settings.start_after_s + settings.seconds + 3;
  const fs::path ansible_log = dir / "ansible.log";
  const int rc =
      run_playbook(prepared.out, "preflight", "",
                   {"-e", "ptgraph_probe_duration_s=" + std::to_string(duration_s)}, ansible_log);
  watcher.terminate();
  watcher.wait_for(std::chrono::seconds(5));
  if (rc == 127) return exit_status::kUsage;

  std::map<std::string, std::optional<deploy::HostFacts>> facts;
  for (const auto& h : prepared.plan.hosts) {
    std::string error;
    facts[h.name] = deploy::read_host_facts(dir / (h.name + ".json"), error);
    if (!error.empty()) std::cerr << "ptgraph preflight: " << error << "\n";
  }
  deploy::PreflightLimits limits;
  limits.max_clock_offset_ms = prepared.graph.max_clock_offset_ms;
  limits.max_latency_ms = args.value(o.max_latency);
  limits.min_free_mb = static_cast<std::uintmax_t>(args.value(o.min_free_mb));
  auto rows = deploy::evaluate_preflight(prepared.plan, facts, clock_offsets(status_log), edges,
                                         settings, limits);
  // Why a host did not answer, in Ansible's words.
  const auto reasons = unreachable_reasons(ansible_log);
  for (auto& r : rows) {
    const auto reason = reasons.find(r.subject);
    if (r.check == "ssh" && !r.ok) {
      r.detail += reason != reasons.end() ? ": " + reason->second
                                          : " (" + ansible_log.string() + " says why)";
    }
  }
  std::cout << deploy::format_preflight(rows, args.has(o.json)) << std::flush;
  const bool passed = std::all_of(rows.begin(), rows.end(), [](const auto& r) { return r.ok; });
  return passed ? exit_status::kSuccess : exit_status::ptgraph::kPreflightFailed;
}

}  // namespace ptg::tools
