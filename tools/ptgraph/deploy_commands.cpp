#include "tools/ptgraph/deploy_commands.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <iostream>
#include <system_error>

#include "graph/deploy/ansible.hpp"
#include "graph/deploy/deploy_plan.hpp"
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

std::string command_text(const cli::ParsedArgs& args, const DeployOptions& o,
                         const std::string& graph_file, const std::string& verb) {
  std::string text =
      "ptgraph deploy " + graph_file + " --inventory " + args.get(o.inventory)->string();
  if (args.has(o.out)) text += " -o " + args.get(o.out)->string();
  if (args.has(o.package)) text += " --package " + args.get(o.package)->string();
  return text + " " + verb;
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

// ansible-playbook DIR/VERB.yml [--limit HOST] [-e ...], with DIR's ansible.cfg; its output
// goes to this terminal. The exit status of ansible-playbook (127 when it is not installed).
int run_playbook(const fs::path& dir, const std::string& verb, const std::string& host,
                 const std::vector<std::string>& extra) {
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
  std::cerr << "ptgraph deploy: ansible-playbook";
  for (const auto& a : args) std::cerr << " " << a;
  std::cerr << "\n";
  graph::ChildProcess playbook(
      {.executable = ansible->string(),
       .args = args,
       .output = std::nullopt,
       .environment = {"ANSIBLE_CONFIG=" + (abs / "ansible.cfg").string()}});
  std::optional<int> rc;
  while (!(rc = playbook.wait_for(std::chrono::hours(1)))) {
  }
  return *rc;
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
  if (!args.has(o.inventory)) {
    return usage_error("deploy: missing --inventory FILE (each host's address and ssh target)",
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

  int status = exit_status::kSuccess;
  const fs::path graph_file = ops[0];
  const auto checked = checked_graph(graph_file, "deploy", status);
  if (!checked) return status;

  const fs::path inventory_file = *args.get(o.inventory);
  graph::Diagnostics diagnostics;
  const auto inventory = graph::load_inventory_file(inventory_file, diagnostics);
  std::string version = kPackageVersion;
  std::string package;
  std::uintmax_t package_bytes = 0;
  if (const auto deb = args.get(o.package)) {
    std::error_code ec;
    if (!fs::is_regular_file(*deb, ec)) {
      std::cerr << "ptgraph deploy: --package " << deb->string() << ": no such file\n";
      return exit_status::kUsage;
    }
    version = version_of_package(*deb);
    if (version.empty()) {
      std::cerr << "ptgraph deploy: --package " << deb->string()
                << ": expected a file named ptgraph_VERSION_ARCH.deb (tools/package)\n";
      return exit_status::kUsage;
    }
    package = fs::absolute(*deb).lexically_normal().string();
    package_bytes = fs::file_size(*deb, ec);
  }
  deploy::DeployPlan plan;
  if (!diagnostics.has_errors()) {
    plan = deploy::plan_deploy(checked->document, checked->graph, inventory, inventory_file,
                               fs::current_path(), version, diagnostics);
  }
  std::cerr << diagnostics.format();
  if (diagnostics.has_errors()) {
    std::cerr << "ptgraph deploy: nothing written, no host touched\n";
    return exit_status::ptgraph::kInvalidGraph;
  }
  if (!host.empty() && std::none_of(plan.hosts.begin(), plan.hosts.end(),
                                    [&](const auto& h) { return h.name == host; })) {
    std::string names;
    for (const auto& h : plan.hosts) names += (names.empty() ? "" : ", ") + h.name;
    std::cerr << "ptgraph deploy " << verb << ": '" << host << "' is not a host of graph "
              << plan.graph << " (its hosts: " << names << "); no host touched\n";
    return exit_status::kUsage;
  }

  const fs::path out = args.get(o.out).value_or(fs::path("deploy-" + plan.graph));
  deploy::AnsibleSettings settings;
  settings.base = fs::current_path().string();
  settings.inventory_file = fs::absolute(inventory_file).lexically_normal().string();
  settings.package = package;
  settings.package_bytes = package_bytes;
  settings.ptgraph = self_executable();
  for (const auto& address : args.all(o.interfaces)) {
    settings.network.insert(settings.network.end(), {"--interface", address});
  }
  settings.healthy_within_s = static_cast<int>(args.value(o.healthy_within));
  settings.command = command_text(args, o, graph_file.string(), verb);
  if (!write_files(out, deploy::ansible_files(plan, settings))) return exit_status::kUsage;

  if (verb == "plan") {
    std::cout << deploy::format_plan(plan, args.has(o.json));
    if (!args.has(o.json)) {
      std::cout << "\nwrote " << out.string() << "/: ansible.cfg, inventory.yml, check.yml, "
                << "push.yml, up.yml, down.yml, restart.yml, rollout.yml, logs.yml (cd "
                << out.string() << " && ansible-playbook push.yml)\n";
    }
    return exit_status::kSuccess;
  }
  if (verb == "status") {
    // From an operator's machine on a loaded rig, discovering every host and hearing one status
    // from each takes longer than status's 2.5 s default (seen on the deploy test's hosts).
    std::vector<std::string> status_args = {
        "status", graph_file.string(), "--inventory", inventory_file.string(), "--wait", "5"};
    status_args.insert(status_args.end(), settings.network.begin(), settings.network.end());
    graph::ChildProcess child(
        {.executable = settings.ptgraph, .args = status_args, .output = std::nullopt});
    std::optional<int> rc;
    while (!(rc = child.wait_for(std::chrono::hours(1)))) {
    }
    return *rc;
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
    std::ifstream in(log_file);
    if (!in) {
      std::cerr << "ptgraph deploy logs: " << log_file.string() << " was not written\n";
      return exit_status::ptgraph::kDeployFailed;
    }
    std::cout << in.rdbuf();
  }
  return exit_status::kSuccess;
}

}  // namespace ptg::tools
