#include "tools/ptgraph/deploy_commands.hpp"

#include <fstream>
#include <iostream>
#include <system_error>

#include "graph/deploy/ansible.hpp"
#include "graph/deploy/deploy_plan.hpp"
#include "graph/loader/inventory.hpp"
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

}  // namespace

int deploy_command(const DeployOptions& o, const cli::ParsedArgs& args) {
  const auto& ops = args.operands();
  if (ops.empty()) return usage_error("deploy: missing GRAPH", "deploy");
  if (ops.size() < 2) return usage_error("deploy: missing VERB (plan)", "deploy");
  if (!args.has(o.inventory)) {
    return usage_error("deploy: missing --inventory FILE (each host's address and ssh target)",
                       "deploy");
  }
  const std::string& verb = ops[1];
  if (verb != "plan") {
    const bool known = verb == "push" || verb == "up" || verb == "down" || verb == "restart" ||
                       verb == "status" || verb == "rollout" || verb == "logs";
    return usage_error(known ? "deploy " + verb +
                                   ": not built yet; `deploy ... plan` writes the playbooks, "
                                   "which ansible-playbook runs by hand"
                             : "deploy: unknown verb '" + verb + "' (expected plan)",
                       "deploy");
  }
  if (ops.size() > 2) return usage_error("deploy: unexpected argument '" + ops[2] + "'", "deploy");

  int status = exit_status::kSuccess;
  const fs::path graph_file = ops[0];
  const auto checked = checked_graph(graph_file, "deploy", status);
  if (!checked) return status;

  const fs::path inventory_file = *args.get(o.inventory);
  graph::Diagnostics diagnostics;
  const auto inventory = graph::load_inventory_file(inventory_file, diagnostics);
  std::string version = kPackageVersion;
  std::string package;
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

  const fs::path out = args.get(o.out).value_or(fs::path("deploy-" + plan.graph));
  deploy::AnsibleSettings settings;
  settings.base = fs::current_path().string();
  settings.inventory_file = fs::absolute(inventory_file).lexically_normal().string();
  settings.package = package;
  settings.ptgraph = self_executable();
  settings.command = command_text(args, o, graph_file.string(), verb);
  if (!write_files(out, deploy::ansible_files(plan, settings))) return exit_status::kUsage;
  std::cout << deploy::format_plan(plan, args.has(o.json));
  if (!args.has(o.json)) {
    std::cout << "\nwrote " << out.string() << "/: inventory.yml, push.yml, up.yml, down.yml, "
              << "restart.yml, rollout.yml, logs.yml (ansible-playbook -i " << out.string()
              << "/inventory.yml " << out.string() << "/push.yml)\n";
  }
  return exit_status::kSuccess;
}

}  // namespace ptg::tools
