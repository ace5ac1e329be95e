#include "graph/loader/inventory.hpp"

#include <arpa/inet.h>

#include "components/files/yaml_reading.hpp"

namespace ptg::graph {

namespace {

constexpr std::uintmax_t kMaxBytes = 1U << 20U;

bool is_ipv4(const std::string& s) {
  in_addr out{};
  return inet_pton(AF_INET, s.c_str(), &out) == 1;
}

}  // namespace

Inventory load_inventory_file(const std::filesystem::path& file, Diagnostics& diagnostics) {
  const auto yaml =
      files::read_yaml_file(file, "host inventory", {.max_bytes = kMaxBytes}, diagnostics);
  if (!yaml) return {};
  const auto at = [&](const YAML::Mark& m) { return yaml->at(m); };
  const YAML::Node& root = yaml->root();
  if (!root.IsMap() || !root["hosts"] || !root["hosts"].IsMap()) {
    diagnostics.error(at(root.Mark()), "hosts",
                      "expected a mapping hosts: { NAME: { address: IPv4 } }");
    return {};
  }
  Inventory inventory;
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key == "hosts") continue;
    if (key == "ntp" && kv.second.IsScalar() && !kv.second.Scalar().empty()) {
      inventory.ntp = kv.second.Scalar();
    } else if (key == "ntp") {
      diagnostics.error(at(kv.second.Mark()), "ntp",
                        "expected the NTP server's address or name (ntp: 192.168.1.1)");
    } else {
      diagnostics.error(at(kv.first.Mark()), key, "unknown key", "expected hosts or ntp");
    }
  }
  for (const auto& kv : root["hosts"]) {
    const std::string host = kv.first.Scalar();
    const std::string key = "hosts." + host;
    if (!kv.second.IsMap()) {
      diagnostics.error(at(kv.second.Mark()), key, "expected { address: IPv4 }");
      continue;
    }
    InventoryHost h;
    h.where = at(kv.first.Mark());
    bool ok = true;
    for (const auto& field : kv.second) {
      const std::string f = field.first.Scalar();
      if (f == "address") {
        h.address = field.second.IsScalar() ? field.second.Scalar() : "";
        if (!is_ipv4(h.address)) {
          diagnostics.error(at(field.second.Mark()), key + ".address",
                            "'" + h.address + "' is not an IPv4 address (e.g. 192.168.1.10)");
          ok = false;
        }
      } else if (f == "ssh") {
        h.ssh = field.second.IsScalar() ? field.second.Scalar() : "";
      } else {
        diagnostics.error(at(field.first.Mark()), key + "." + f, "unknown key",
                          "expected address or ssh");
        ok = false;
      }
    }
    if (h.address.empty() && ok) {
      diagnostics.error(h.where, key + ".address", "missing: every host needs its IPv4 address");
      ok = false;
    }
    if (ok) inventory.hosts.emplace(host, h);
  }
  return inventory;
}

}  // namespace ptg::graph
