// What `ptgraph deploy` puts where: per host of a graph its inventory entry, its components and
// the files it needs, all of one release. The graph file, its includes and its calibration
// files go to every host (each host loads the whole graph); a file a component reads (a param
// its contract marks with reads_file) goes to that component's host. Paths are kept relative
// to the base directory (where `ptgraph run` would run, as the graphs name their files), so a
// release directory on a host mirrors it. No DDS, no ssh: a plan is data.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "graph/loader/inventory.hpp"
#include "graph/model/diagnostics.hpp"
#include "graph/model/graph_document.hpp"
#include "graph/model/resolved_graph.hpp"

namespace ptg::deploy {

// Where the package's unit runs graphs: kStateRoot/GRAPH holds the releases and the `current`
// link.
inline constexpr const char* kStateRoot = "/var/lib/ptgraph";

struct DeployFile {
  std::string path;        // relative to the base directory, normalised: configs/zones/doorway.yaml
  std::string why;         // graph file, include, calibration, or COMPONENT.params.NAME
  bool directory = false;  // a folder a component reads whole (source.pcd's path)
  std::uintmax_t bytes = 0;
};

struct HostDeploy {
  std::string name;
  graph::InventoryHost inventory;
  bool master = false;                  // the graph's first host
  std::vector<std::string> components;  // NAME (TYPE)
  std::vector<DeployFile> files;        // what this host gets, the graph's files first
  std::vector<std::string> writes;      // files its components write, relative to the release
};

struct DeployPlan {
  std::string graph;       // the graph's name: the unit is ptgraph@GRAPH.service
  std::string graph_file;  // relative to the base directory
  std::string version;     // the package's version
  std::string files_hash;  // FNV-1a over every pushed file's path and bytes, and the inventory
  std::string release;     // VERSION-HASH8: the release directory's name on every host
  std::string ntp;         // the inventory's NTP server; "" when the master serves the time
  std::vector<HostDeploy> hosts;  // in the graph's order, the master first

  std::string graph_root() const { return std::string(kStateRoot) + "/" + graph; }
  std::string release_dir() const { return graph_root() + "/releases/" + release; }
};

// Errors (in `diagnostics`, each with the file and line that caused it): a host of the graph
// missing from the inventory or without its ssh target; a file a component reads that does
// not exist, or lies outside `base`, or is named by an absolute path. Warnings: a file a
// component writes outside the release directory (the unit may write under /var/lib/ptgraph
// only).
DeployPlan plan_deploy(const graph::GraphDocument& document, const graph::ResolvedGraph& graph,
                       const graph::Inventory& inventory,
                       const std::filesystem::path& inventory_file,
                       const std::filesystem::path& base, const std::string& version,
                       graph::Diagnostics& diagnostics);

// "user@host" as Ansible's ansible_user and ansible_host; a bare "host" has no user.
struct SshTarget {
  std::string user;
  std::string host;
};
SshTarget parse_ssh_target(const std::string& ssh);

// What `host` gets as /etc/chrony/conf.d/ptgraph.conf: without an NTP server in the inventory
// the master serves the clients (`allow` each, `local stratum 10`, so that it serves before it
// is synchronised itself) and every client follows it; with one, every host follows it.
std::string chrony_conf(const DeployPlan& plan, const HostDeploy& host);
// "serves the clients" or "follows ADDRESS".
std::string time_role(const DeployPlan& plan, const HostDeploy& host);

// The plan as the table `ptgraph deploy ... plan` prints, or one JSON object a host.
std::string format_plan(const DeployPlan& plan, bool json);

}  // namespace ptg::deploy
