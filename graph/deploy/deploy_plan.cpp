#include "graph/deploy/deploy_plan.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "graph/model/fnv1a.hpp"
#include "graph/model/json.hpp"

namespace ptg::deploy {
namespace fs = std::filesystem;

namespace {

// Each piece ends with the byte 0xFF (never in a path or a text file), so that a byte moved
// from one piece to the next changes the hash.
class PieceHash {
 public:
  void add(std::string_view bytes) {
    hash_.add(bytes);
    hash_.add("\xff");
  }
  std::string hex() const { return hash_.hex(); }

 private:
  graph::Fnv1a hash_;
};

std::string file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// `given` relative to `base` when it lies inside it; "" otherwise.
std::string relative_inside(const fs::path& given, const fs::path& base) {
  std::error_code ec;
  const auto abs = fs::weakly_canonical(fs::absolute(given, ec), ec);
  if (ec) return {};
  const auto rel = abs.lexically_relative(base);
  if (rel.empty() || *rel.begin() == "..") return {};
  return rel.generic_string();
}

std::uintmax_t size_of(const fs::path& p, bool directory) {
  std::error_code ec;
  if (!directory) return fs::file_size(p, ec);
  std::uintmax_t total = 0;
  for (const auto& entry : fs::recursive_directory_iterator(p, ec)) {
    if (entry.is_regular_file(ec)) total += entry.file_size(ec);
  }
  return total;
}

const graph::ParamLiteral* literal_of(const graph::GraphDocument& document,
                                      const std::string& component, const std::string& param) {
  for (const auto& decl : document.components) {
    if (decl.name != component) continue;
    for (const auto& p : decl.params) {
      if (p.name == param) return &p;
    }
  }
  return nullptr;
}

// An absolute path the unit's ProtectSystem=strict makes read-only.
bool writes_outside_state_root(const std::string& value) {
  const fs::path p = fs::path(value).lexically_normal();
  if (!p.is_absolute()) return false;
  const auto rel = p.lexically_relative(kStateRoot);
  return rel.empty() || *rel.begin() == "..";
}

void add_unique(std::vector<DeployFile>& files, DeployFile file) {
  const bool known = std::any_of(files.begin(), files.end(),
                                 [&](const DeployFile& f) { return f.path == file.path; });
  if (!known) files.push_back(std::move(file));
}

struct Collector {
  const graph::GraphDocument& document;
  const fs::path base;  // canonical
  graph::Diagnostics& diagnostics;

  // A graph file (the top one, an include, a calibration file), as the loader named it.
  std::optional<DeployFile> graph_file(const std::string& name, const std::string& why,
                                       const graph::SourceLocation& where) {
    const auto rel = relative_inside(name, base);
    if (rel.empty()) {
      diagnostics.error(
          where, why,
          "'" + name + "' lies outside " + base.string() + ", the directory deploy pushes from",
          "run deploy from a directory that holds the graph and every file it "
          "names, as `ptgraph run` would run");
      return std::nullopt;
    }
    return DeployFile{rel, why, false, size_of(name, false)};
  }

  // A file or folder a component's param names, relative to the directory ptgraph runs in.
  std::optional<DeployFile> param_file(const graph::ResolvedComponent& c, const std::string& param,
                                       const std::string& value) {
    const auto* literal = literal_of(document, c.name, param);
    const auto where = literal != nullptr ? literal->where : c.where;
    const std::string key = "components." + c.name + ".params." + param;
    if (fs::path(value).is_absolute()) {
      diagnostics.error(where, key,
                        "'" + value +
                            "' is an absolute path: deploy pushes the files a graph "
                            "reads relative to the directory it runs in",
                        "name it relative to " + base.string());
      return std::nullopt;
    }
    const fs::path on_disk = base / value;
    std::error_code ec;
    if (!fs::exists(on_disk, ec)) {
      diagnostics.error(where, key,
                        "'" + value + "' does not exist (looked for " + on_disk.string() + ")",
                        "deploy pushes each file a component reads; create it or fix the path");
      return std::nullopt;
    }
    const auto rel = relative_inside(on_disk, base);
    if (rel.empty()) {
      diagnostics.error(where, key, "'" + value + "' lies outside " + base.string(),
                        "deploy pushes only files inside the directory it runs in");
      return std::nullopt;
    }
    const bool directory = fs::is_directory(on_disk, ec);
    return DeployFile{rel, c.name + ".params." + param, directory, size_of(on_disk, directory)};
  }
};

}  // namespace

SshTarget parse_ssh_target(const std::string& ssh) {
  const auto at = ssh.find('@');
  if (at == std::string::npos) return {"", ssh};
  return {ssh.substr(0, at), ssh.substr(at + 1)};
}

DeployPlan plan_deploy(const graph::GraphDocument& document, const graph::ResolvedGraph& graph,
                       const graph::Inventory& inventory, const fs::path& inventory_file,
                       const fs::path& base, const std::string& version,
                       graph::Diagnostics& diagnostics) {
  DeployPlan plan;
  plan.graph = graph.name;
  plan.version = version;
  std::error_code ec;
  Collector collect{document, fs::weakly_canonical(fs::absolute(base), ec), diagnostics};

  std::vector<DeployFile> shared;
  for (std::size_t i = 0; i < document.files.size(); ++i) {
    const auto why = i == 0 ? std::string("graph file") : std::string("include");
    graph::SourceLocation where{document.files[i], 1, 1};
    if (auto f = collect.graph_file(document.files[i], why, where)) {
      if (i == 0) plan.graph_file = f->path;
      add_unique(shared, std::move(*f));
    }
  }
  for (const auto& c : document.calibration_files) {
    if (auto f = collect.graph_file(c.value, "calibration", c.where)) {
      add_unique(shared, std::move(*f));
    }
  }

  for (std::size_t i = 0; i < graph.hosts.size(); ++i) {
    HostDeploy host;
    host.name = graph.hosts[i];
    host.master = i == 0;
    const auto entry = inventory.hosts.find(host.name);
    const graph::SourceLocation inventory_where{inventory_file.string(), 0, 0};
    if (entry == inventory.hosts.end()) {
      diagnostics.error(
          inventory_where, "hosts." + host.name,
          "host '" + host.name + "' of graph '" + graph.name + "' is not in the inventory",
          "add `" + host.name + ": { address: A.B.C.D, ssh: USER@MACHINE }`");
    } else {
      host.inventory = entry->second;
      if (host.inventory.ssh.empty()) {
        diagnostics.error(entry->second.where, "hosts." + host.name + ".ssh",
                          "host '" + host.name +
                              "' has no ssh target: deploy reaches each "
                              "host over ssh",
                          "add `ssh: USER@MACHINE` (the user may sudo)");
      }
    }
    host.files = shared;
    plan.hosts.push_back(std::move(host));
  }

  for (const auto& c : graph.components) {
    if (c.contract == nullptr) continue;
    const auto host = std::find_if(plan.hosts.begin(), plan.hosts.end(),
                                   [&](const HostDeploy& h) { return h.name == c.host; });
    if (host == plan.hosts.end()) continue;
    host->components.push_back(c.name + " (" + c.type + ")");
    for (const auto& spec : c.contract->params()) {
      if (spec.file == component::FileRole::kNone || !c.params.has(spec.name)) continue;
      const auto& value = c.params.text(spec.name);
      if (value.empty()) continue;
      if (spec.file == component::FileRole::kReads) {
        if (auto f = collect.param_file(c, spec.name, value)) add_unique(host->files, *f);
      } else if (writes_outside_state_root(value)) {
        const auto* literal = literal_of(document, c.name, spec.name);
        diagnostics.warning(
            literal != nullptr ? literal->where : c.where,
            "components." + c.name + ".params." + spec.name,
            "'" + value + "' is outside " + kStateRoot + ": the service may write only there",
            "name it relative to the release directory");
      } else {
        host->writes.push_back(value);
      }
    }
  }

  PieceHash hash;
  std::set<std::string> hashed;
  for (const auto& host : plan.hosts) {
    for (const auto& f : host.files) {
      if (!hashed.insert(f.path).second) continue;
      hash.add(f.path);
      if (f.directory) {
        std::vector<fs::path> inside;
        for (const auto& e : fs::recursive_directory_iterator(collect.base / f.path, ec)) {
          if (e.is_regular_file(ec)) inside.push_back(e.path());
        }
        std::sort(inside.begin(), inside.end());
        for (const auto& p : inside) {
          hash.add(p.lexically_relative(collect.base).generic_string());
          hash.add(file_bytes(p));
        }
      } else {
        hash.add(file_bytes(collect.base / f.path));
      }
    }
  }
  hash.add(file_bytes(inventory_file));
  hash.add(version);
  plan.files_hash = hash.hex();
  plan.release = version + "-" + plan.files_hash.substr(0, 8);
  plan.ntp = inventory.ntp;
  return plan;
}

std::string time_role(const DeployPlan& plan, const HostDeploy& host) {
  if (!plan.ntp.empty()) return "follows " + plan.ntp;
  if (host.master) return "serves the clients";
  return "follows " + plan.hosts.front().inventory.address + " (" + plan.hosts.front().name + ")";
}

std::string chrony_conf(const DeployPlan& plan, const HostDeploy& host) {
  std::string out = "# Written by ptgraph deploy for graph " + plan.graph + ": " + host.name + " " +
                    time_role(plan, host) + ".\n";
  if (!plan.ntp.empty()) return out + "server " + plan.ntp + " iburst prefer\n";
  if (host.master) {
    for (const auto& h : plan.hosts) {
      if (!h.master) out += "allow " + h.inventory.address + "\n";
    }
    return out + "local stratum 10\n";
  }
  return out + "server " + plan.hosts.front().inventory.address +
         " iburst prefer minpoll 4 maxpoll 6\n";
}

namespace {

std::string json_host(const DeployPlan& plan, const HostDeploy& h) {
  namespace json = graph::json;
  std::string out =
      "{\"graph\": " + json::quote(plan.graph) + ", \"release\": " + json::quote(plan.release) +
      ", \"host\": " + json::quote(h.name) + ", \"master\": " + (h.master ? "true" : "false") +
      ", \"address\": " + json::quote(h.inventory.address) +
      ", \"ssh\": " + json::quote(h.inventory.ssh) +
      ", \"unit\": " + json::quote("ptgraph@" + plan.graph + ".service") +
      ", \"release_dir\": " + json::quote(plan.release_dir()) +
      ", \"time\": " + json::quote(time_role(plan, h)) +
      ", \"components\": " + json::list(h.components) + ", \"files\": [";
  for (std::size_t i = 0; i < h.files.size(); ++i) {
    const auto& f = h.files[i];
    out += std::string(i == 0 ? "" : ", ") + "{\"path\": " + json::quote(f.path) +
           ", \"why\": " + json::quote(f.why) +
           ", \"directory\": " + (f.directory ? "true" : "false") +
           ", \"bytes\": " + std::to_string(f.bytes) + "}";
  }
  out += "], \"writes\": " + json::list(h.writes) + "}";
  return out;
}

}  // namespace

std::string format_plan(const DeployPlan& plan, bool json) {
  std::ostringstream out;
  if (json) {
    for (const auto& h : plan.hosts) out << json_host(plan, h) << "\n";
    return out.str();
  }
  out << "graph " << plan.graph << " (" << plan.graph_file << "), release " << plan.release << "\n";
  out << "each host: " << plan.release_dir() << ", linked as " << plan.graph_root()
      << "/current; unit ptgraph@" << plan.graph << ".service\n";
  for (const auto& h : plan.hosts) {
    out << "\n"
        << h.name << (h.master ? " (master)" : "") << "  " << h.inventory.address << "  ssh "
        << (h.inventory.ssh.empty() ? "-" : h.inventory.ssh) << "\n";
    out << "  time: " << time_role(plan, h) << " (chrony)\n";
    out << "  components: " << h.components.size() << "\n";
    for (const auto& c : h.components) out << "    " << c << "\n";
    std::uintmax_t total = 0;
    for (const auto& f : h.files) total += f.bytes;
    out << "  files: " << h.files.size() << ", " << files::size_text(total) << "\n";
    for (const auto& f : h.files) {
      out << "    " << f.path << (f.directory ? "/" : "") << "  (" << f.why << ", "
          << files::size_text(f.bytes) << ")\n";
    }
    for (const auto& w : h.writes) out << "    writes " << w << "\n";
  }
  return out.str();
}

}  // namespace ptg::deploy
