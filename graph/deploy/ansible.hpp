// The Ansible files `ptgraph deploy` writes from a plan, kept in a directory so that an operator
// can read them and run them by hand (`ansible-playbook -i inventory.yml push.yml`): an
// inventory that holds every value of the plan (hosts, addresses, ssh targets, files, release),
// and playbooks that hold none. On a host whose PID 1 is systemd the service is the package's
// ptgraph@GRAPH.service; elsewhere the same command runs under daemon(1) (Debian's daemon),
// which restarts it when it dies.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "graph/deploy/deploy_plan.hpp"

namespace ptg::deploy {

struct AnsibleSettings {
  std::string base;            // absolute: where the files are read on the control machine
  std::string inventory_file;  // absolute: the rig's inventory, pushed as inventory.yaml
  std::string package;         // absolute path of the .deb to push; "" pushes none
  std::uintmax_t package_bytes = 0;
  std::string ptgraph;               // the ptgraph binary on the control machine (rollout's check)
  std::vector<std::string> network;  // its --interface options for the rig's LAN
  std::string command;               // the deploy command line that wrote the files, for the header
  int healthy_within_s = 30;         // rollout: how long a restarted host has to be healthy
};

// File name (relative to the output directory) and text, in the order they should be read.
std::vector<std::pair<std::string, std::string>> ansible_files(const DeployPlan& plan,
                                                               const AnsibleSettings& settings);

}  // namespace ptg::deploy
