// The host inventory (DESIGN section 3): where each host of a rig is on the network, kept apart
// from graph files so that a graph moves to another rig unchanged. YAML:
//
//   hosts:
//     master:  { address: 192.168.1.10 }
//     client1: { address: 192.168.1.21, ssh: ptg@client1 }
//   ntp: 192.168.1.1     # optional: the time server every host follows; else the master serves
//
// `ptgraph run FILE --host NAME --inventory deploy/inventory.yaml` binds DDS to NAME's address
// and discovers the other hosts by unicast at theirs. Every error names its line and column.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "graph/model/diagnostics.hpp"

namespace ptg::graph {

struct InventoryHost {
  std::string address;  // IPv4, dotted quad
  std::string ssh;      // "user@host" for deployment scripts; may be empty
  SourceLocation where;
};

struct Inventory {
  std::map<std::string, InventoryHost> hosts;
  std::string ntp;  // the rig's NTP server (IPv4 or name); "" when the master serves the time
};

Inventory load_inventory_file(const std::filesystem::path& file, Diagnostics& diagnostics);

}  // namespace ptg::graph
