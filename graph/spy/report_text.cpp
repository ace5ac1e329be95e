#include "graph/spy/report_text.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>

#include "graph/model/wire_names.hpp"

namespace ptg::spy::detail {

std::optional<GraphTopic> split_dds_topic(const std::string& dds,
                                          const std::vector<std::string>& hosts) {
  if (!dds.starts_with("ptg/")) return std::nullopt;
  const auto slash = dds.find('/', 4);
  if (slash == std::string::npos) return std::nullopt;
  GraphTopic t{dds.substr(4, slash - 4), dds.substr(slash + 1)};
  for (const auto& h : hosts) {
    if (t.topic.starts_with(h + "/")) {
      t.topic = t.topic.substr(h.size() + 1);
      break;
    }
  }
  return t;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string short_type(const std::string& type) {
  const auto at = type.rfind(':');
  return at == std::string::npos ? type : type.substr(at + 1);
}

bool is_runtime_topic(const std::string& dds) {
  return dds.starts_with("ptgraph/");
}

std::string machine_of(const ParticipantInfo& p, const HostRecord* rec) {
  if (rec != nullptr && rec->status && !rec->status->machine().to_string().empty()) {
    return rec->status->machine().to_string();
  }
  if (rec != nullptr && !rec->heartbeat_machine.empty()) return rec->heartbeat_machine;
  if (p.hostname.empty()) return "";
  return p.hostname + (p.addresses.empty() ? "" : " (" + p.addresses + ")");
}

std::string machine_name(const std::string& machine) {
  return machine.substr(0, machine.find(' '));
}

std::vector<std::string> hosts_known(const SpyContext& c) {
  std::vector<std::string> hosts;
  if (c.graph != nullptr) hosts = c.graph->hosts;
  for (const auto& [key, r] : c.view->hosts()) {
    if (std::find(hosts.begin(), hosts.end(), key.second) == hosts.end()) {
      hosts.push_back(key.second);
    }
  }
  return hosts;
}

std::set<std::string> ipv4_addresses(const std::string& text) {
  std::set<std::string> found;
  std::size_t i = 0;
  while (i < text.size()) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() &&
           (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.')) {
      ++j;
    }
    const std::string word = text.substr(i, j - i);
    if (std::count(word.begin(), word.end(), '.') == 3 && word.front() != '.' &&
        word.back() != '.' && word.find("..") == std::string::npos) {
      found.insert(word);
    }
    i = j;
  }
  return found;
}

std::string host_label(const SpyContext& c, const ParticipantInfo* p) {
  if (p == nullptr) return "?";
  if (p->ptgraph && !p->ptgraph->host.empty()) return p->ptgraph->host;
  if (const auto* rec = c.view->host_of(*p)) return rec->host;
  if (p->ptgraph) {  // a ptgraph process of no host (status, a spy): its machine
    const std::string m = machine_of(*p, nullptr);
    return m.empty() ? "?" : machine_name(m);
  }
  // Another program on a ptgraph host's machine: the host whose status names one of its
  // addresses (network namespaces share one host name, so the name alone says little).
  const auto mine = ipv4_addresses(p->addresses);
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status || mine.empty()) continue;
    const auto theirs = ipv4_addresses(rec.status->machine().to_string());
    if (std::any_of(mine.begin(), mine.end(), [&](const auto& a) { return theirs.contains(a); })) {
      return key.second;
    }
  }
  const std::string m = machine_of(*p, nullptr);
  return m.empty() ? "?" : machine_name(m);
}

std::string process_label(const ParticipantInfo* p) {
  if (p == nullptr) return "";
  // A Fast DDS participant's name (its ENTITY_NAME) stands in for the process of others.
  std::string name = p->ptgraph ? "" : p->process;
  if (p->ptgraph) {
    switch (p->ptgraph->role) {
      case graph::ParticipantRole::kHost:
      case graph::ParticipantRole::kLocal:
        name = "ptgraph run";
        break;
      case graph::ParticipantRole::kStatus:
        name = "ptgraph status";
        break;
      case graph::ParticipantRole::kSpy:
        name = "ptgraph spy";
        break;
    }
  }
  const std::uint32_t pid = p->ptgraph ? p->ptgraph->pid : p->pid;
  if (pid != 0) name += (name.empty() ? "pid " : " ") + std::to_string(pid);
  return name;
}

std::string component_of(const SpyContext& c, const ParticipantInfo* p, const std::string& dds,
                         bool writer) {
  if (p == nullptr) return "";
  const auto* rec = c.view->host_of(*p);
  if (rec == nullptr || !rec->status) return "";
  const auto t = split_dds_topic(dds, hosts_known(c));
  if (!t) return "";
  std::string names;
  for (const auto& comp : rec->status->components()) {
    for (const auto& port : comp.ports()) {
      if (port.topic().to_string() == t->topic && port.is_input() != writer) {
        const std::string n = comp.name().to_string() + "." + port.port().to_string();
        names += (names.empty() ? "" : ", ") + n;
      }
    }
  }
  return names;
}

std::string most_common(const std::vector<std::string>& values) {
  std::map<std::string, int> count;
  for (const auto& v : values) {
    if (!v.empty()) ++count[v];
  }
  std::string best;
  int n = 0;
  for (const auto& [v, k] : count) {
    if (k > n) {
      best = v;
      n = k;
    }
  }
  return best;
}

double mbps(double bytes_per_s) {
  return bytes_per_s * 8 / 1e6;
}

}  // namespace ptg::spy::detail
