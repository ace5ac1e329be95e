#include "graph/spy/reports.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>
#include <tuple>

#include "graph/model/json.hpp"
#include "graph/model/wire_names.hpp"

namespace ptg::spy {

namespace {

namespace json = graph::json;

// One sample on the wire: RTPS header 20 + INFO_TS 12 + DATA header 24 + UDP 8 around the
// payload, in IP fragments of 1480 bytes, each with IPv4 20 + Ethernet 14 (the veth counts
// frames without preamble and CRC).
double wire_bytes(double payload) {
  const double datagram = payload + 20 + 12 + 24 + 8;
  return datagram + std::ceil(datagram / 1480) * (20 + 14);
}
// Metatraffic, measured on one veth of the three-host mesh of tests/tools/spy_test.sh (a raw
// capture while the demo ran; every figure on the wire, Ethernet header included):
// - a ptgraph host's participant announces itself (SPDP, 566 bytes) every 3 s to each of the
//   32 participant ports it probes on every peer (dds::ParticipantConfig's
//   participants_per_peer), and once more to each participant it discovered there;
// - a reliable writer sends a HEARTBEAT (154 bytes) every 100 ms (graph/dds) while a reader
//   has not acknowledged its last sample, and the reader answers with an ACKNACK (166 bytes):
//   up to 10 a second each way per reader host, fewer for a writer that writes less often
//   (0 to 10 a second were seen for the 1 Hz status and 4 Hz heartbeats together);
// - the spy's own participant (Cyclone DDS: its announcements to 10 participant indices of
//   each peer every 4.4 s, its acknowledgements) sends about 1200 bytes a second to each host.
constexpr double kSpdpWireBytes = 566;
constexpr double kSpdpPeriodS = 3;
constexpr double kProbedPortsPerPeer = 32;
constexpr double kHeartbeatWireBytes = 154;
constexpr double kAcknackWireBytes = 166;
constexpr double kHeartbeatsPerSecond = 10;
constexpr double kSpyToHostWireBytesPerSecond = 1200;
// The runtime's own topics, at HostOptions' default periods.
constexpr double kStatusPerSecond = 1;
constexpr double kHeartbeatPerSecond = 4;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

class Table {
 public:
  explicit Table(std::vector<std::string> headers) : rows_{std::move(headers)} {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string format() const {
    std::vector<std::size_t> width;
    for (const auto& r : rows_) {
      if (width.size() < r.size()) width.resize(r.size(), 0);
      for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
    }
    std::string out;
    for (const auto& r : rows_) {
      std::string line;
      for (std::size_t i = 0; i < r.size(); ++i) {
        line += r[i];
        if (i + 1 < r.size()) line.append(width[i] - r[i].size() + 2, ' ');
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
    return out;
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

// One JSON object built field by field.
class JsonLine {
 public:
  JsonLine& text(const std::string& key, const std::string& v) { return raw(key, json::quote(v)); }
  JsonLine& number(const std::string& key, double v) {
    return raw(key, std::isfinite(v) ? json::number(v) : "null");
  }
  JsonLine& maybe(const std::string& key, const std::optional<double>& v) {
    return v ? number(key, *v) : raw(key, "null");
  }
  JsonLine& integer(const std::string& key, std::int64_t v) { return raw(key, std::to_string(v)); }
  JsonLine& flag(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonLine& raw(const std::string& key, const std::string& v) {
    out_ += (out_.empty() ? "{" : ", ") + json::quote(key) + ": " + v;
    return *this;
  }
  std::string line() const { return (out_.empty() ? "{" : out_) + "}\n"; }

 private:
  std::string out_;
};

// "ptg/GRAPH/TOPIC" or "ptg/GRAPH/HOST/TOPIC" -> graph and topic, else nullopt.
struct GraphTopic {
  std::string graph;
  std::string topic;
};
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

// The operating system's host name part of "name (addresses)".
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

// The dotted IPv4 addresses in a text ("10.0.0.2, 10.0.1.2", "udp/10.0.0.2:7410@3").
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

}  // namespace

std::string format_number(double value, int digits) {
  return fixed(value, digits);
}

std::string clock_time(std::int64_t wall_ns) {
  const std::time_t t = static_cast<std::time_t>(wall_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%H:%M:%S", &tm);
  return buf;
}

std::set<std::string> SpyContext::heavy_types() const {
  if (graph != nullptr) return graph->forbidden_types;
  return kDefaultHeavyTypes;
}

// ---------------------------------------------------------------- hosts

std::vector<HostRow> host_rows(const SpyContext& c) {
  std::vector<HostRow> rows;
  std::set<std::pair<std::string, std::string>> hosts_with_rows;
  for (const auto& [guid, p] : c.view->participants()) {
    if (p.is_self) continue;
    HostRow r;
    r.guid = guid_prefix_hex(guid);
    r.vendor = p.vendor();
    const auto* rec = c.view->host_of(p);
    if (p.ptgraph) {
      r.graph = p.ptgraph->graph;
      r.role = std::string(graph::role_name(p.ptgraph->role));
      r.host = p.ptgraph->host;
    } else if (rec != nullptr) {
      r.graph = rec->graph;
      r.host = rec->host;
      r.role = "host";
    } else if (const std::string h = host_label(c, &p);
               std::ranges::find(c.view->hosts(), h, [](const auto& entry) {
                 return entry.first.second;
               }) != c.view->hosts().end()) {
      r.host = h;  // another program on a ptgraph host's machine
    }
    r.machine = machine_of(p, rec);
    r.process = process_label(&p);
    r.pid = p.ptgraph ? p.ptgraph->pid : p.pid;
    const bool current = rec != nullptr && (rec->heartbeat_pid == 0 || rec->heartbeat_pid == r.pid);
    if (rec != nullptr && current) {
      hosts_with_rows.insert({rec->graph, rec->host});
      if (rec->status) {
        r.version = rec->status->version().to_string();
        r.graph_hash = rec->status->graph_hash().to_string();
        if (r.role == "host") {
          r.clock_offset_ms = rec->status->clock_offset_ms();
          r.clock_jitter_ms = rec->status->clock_jitter_ms();
          r.clock_over_limit = std::abs(*r.clock_offset_ms) > c.max_clock_offset_ms;
        }
      }
      const std::int64_t heard = std::max(rec->heartbeat_received_ns, rec->status_received_ns);
      if (heard != 0) r.heard_s_ago = static_cast<double>(c.now_ns - heard) / 1e9;
    }
    if (!p.alive) {
      r.state = "lost since " + clock_time(p.lost_since_ns);
    } else if (rec != nullptr && r.role != "local" && !current) {
      r.state = "replaced by pid " + std::to_string(rec->heartbeat_pid);
    } else if (rec != nullptr && rec->lost && r.role != "local") {
      r.state = "lost since " + clock_time(rec->lost_since_ns);
    } else if (rec != nullptr && rec->joining) {
      r.state = "joining";
      r.up = true;
    } else if (rec != nullptr && rec->returns > 0) {
      r.state = "returned " + clock_time(rec->returned_at_ns);
      r.up = true;
    } else {
      r.state = p.returns > 0 ? "returned" : "up";
      r.up = true;
    }
    rows.push_back(std::move(r));
  }
  // Hosts the runtime reports or the graph names but discovery has not shown.
  for (const auto& [key, rec] : c.view->hosts()) {
    if (hosts_with_rows.contains(key)) continue;
    HostRow r;
    r.graph = rec.graph;
    r.host = rec.host;
    r.role = "host";
    r.vendor = "ptgraph";
    r.machine = rec.status ? rec.status->machine().to_string() : rec.heartbeat_machine;
    r.pid = rec.status ? rec.status->pid() : rec.heartbeat_pid;
    r.process = "ptgraph run pid " + std::to_string(r.pid);
    if (rec.status) {
      r.version = rec.status->version().to_string();
      r.graph_hash = rec.status->graph_hash().to_string();
      r.clock_offset_ms = rec.status->clock_offset_ms();
      r.clock_jitter_ms = rec.status->clock_jitter_ms();
      r.clock_over_limit = std::abs(*r.clock_offset_ms) > c.max_clock_offset_ms;
    }
    const std::int64_t heard = std::max(rec.heartbeat_received_ns, rec.status_received_ns);
    if (heard != 0) r.heard_s_ago = static_cast<double>(c.now_ns - heard) / 1e9;
    r.up = !rec.lost;
    r.state = rec.lost ? "lost since " + clock_time(rec.lost_since_ns) : "up (not discovered)";
    hosts_with_rows.insert(key);
    rows.push_back(std::move(r));
  }
  if (c.graph != nullptr) {
    for (const auto& h : c.graph->hosts) {
      if (hosts_with_rows.contains({c.graph->name, h})) continue;
      HostRow r;
      r.graph = c.graph->name;
      r.host = h;
      r.role = "host";
      r.state = "not seen";
      rows.push_back(std::move(r));
    }
  }
  // Versions and graph hashes unlike most of their graph's hosts.
  std::map<std::string, std::vector<const HostRow*>> by_graph;
  for (const auto& r : rows) {
    if (r.role == "host" && !r.version.empty()) by_graph[r.graph].push_back(&r);
  }
  for (auto& r : rows) {
    if (r.role != "host" || r.version.empty()) continue;
    std::vector<std::string> versions;
    std::vector<std::string> hashes;
    for (const auto* o : by_graph[r.graph]) {
      versions.push_back(o->version);
      hashes.push_back(o->graph_hash);
    }
    r.differs = r.version != most_common(versions) || r.graph_hash != most_common(hashes);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const HostRow& a, const HostRow& b) {
    const auto rank = [](const HostRow& r) { return r.graph.empty() ? 1 : 0; };
    if (rank(a) != rank(b)) return rank(a) < rank(b);
    if (a.graph != b.graph) return a.graph < b.graph;
    return a.host < b.host;
  });
  return rows;
}

std::string format_hosts(const std::vector<HostRow>& rows, bool as_json) {
  std::string out;
  if (as_json) {
    for (const auto& r : rows) {
      out += JsonLine()
                 .text("host", r.host)
                 .text("graph", r.graph)
                 .text("role", r.role)
                 .text("machine", r.machine)
                 .text("process", r.process)
                 .number("pid", r.pid)
                 .text("vendor", r.vendor)
                 .text("version", r.version)
                 .text("graph_hash", r.graph_hash)
                 .flag("differs", r.differs)
                 .maybe("clock_offset_ms", r.clock_offset_ms)
                 .maybe("clock_jitter_ms", r.clock_jitter_ms)
                 .flag("clock_over_limit", r.clock_over_limit)
                 .maybe("heard_s_ago", r.heard_s_ago)
                 .text("state", r.state)
                 .flag("up", r.up)
                 .text("guid_prefix", r.guid)
                 .line();
    }
    return out;
  }
  Table t({"HOST", "GRAPH", "MACHINE", "PROCESS", "VENDOR", "VERSION", "GRAPH HASH", "CLOCK",
           "HEARD", "STATE"});
  for (const auto& r : rows) {
    std::string host = r.host.empty() ? "-" : r.host;
    if (r.role == "local") host += " (local)";
    if (r.role == "status" || r.role == "spy") host = "(" + r.role + ")";
    std::string clock;
    if (r.clock_offset_ms) {
      clock = (*r.clock_offset_ms >= 0 ? "+" : "") + fixed(*r.clock_offset_ms, 1);
      if (r.clock_jitter_ms && *r.clock_jitter_ms > 0) clock += "±" + fixed(*r.clock_jitter_ms, 1);
      clock += " ms";
      if (r.clock_over_limit) clock += " !";
    }
    t.add({host, r.graph.empty() ? "-" : r.graph, r.machine.empty() ? "?" : r.machine, r.process,
           r.vendor, r.version, r.graph_hash + (r.differs ? " *" : ""), clock,
           r.heard_s_ago ? fixed(*r.heard_s_ago, 1) + " s" : "", r.state});
  }
  out = rows.empty() ? "" : t.format();
  if (std::any_of(rows.begin(), rows.end(), [](const HostRow& r) { return r.differs; })) {
    out += "* version or graph files unlike the other hosts of the graph\n";
  }
  if (std::any_of(rows.begin(), rows.end(), [](const HostRow& r) { return r.clock_over_limit; })) {
    out += "! clock offset to the master above the limit\n";
  }
  return out;
}

// ---------------------------------------------------------------- topics

std::vector<TopicRow> topic_rows(const SpyContext& c) {
  std::map<std::string, TopicRow> by_topic;
  std::map<std::string, std::vector<const EndpointInfo*>> writers;
  std::map<std::string, std::vector<const EndpointInfo*>> readers;
  const auto hosts = hosts_known(c);
  for (const auto& [guid, e] : c.view->endpoints()) {
    auto& row = by_topic[e.topic];
    row.dds_topic = e.topic;
    if (row.type.empty()) row.type = e.type;
    const auto* p = c.view->participant(e.participant);
    EndpointRow er;
    er.host = host_label(c, p);
    er.process = process_label(p);
    er.component = component_of(c, p, e.topic, e.writer);
    er.qos = e.qos.describe();
    er.foreign = p == nullptr || !p->ptgraph;
    if (e.type != row.type) er.qos += ", type " + e.type;
    (e.writer ? row.writers : row.readers).push_back(er);
    (e.writer ? writers : readers)[e.topic].push_back(&e);
  }
  std::vector<TopicRow> rows;
  for (auto& [name, row] : by_topic) {
    if (const auto t = split_dds_topic(name, hosts)) row.graph_topic = t->topic;
    row.ptgraph = name.starts_with("ptg/") || is_runtime_topic(name);
    const auto& ws = writers[name];
    const auto& rs = readers[name];
    const auto where = [&](const EndpointInfo& e) {
      const auto* p = c.view->participant(e.participant);
      return "host " + host_label(c, p) + " (" + process_label(p) + ")";
    };
    for (const auto* r : rs) {
      if (ws.empty()) {
        row.problems.push_back("reader on " + where(*r) + ": no writer");
        continue;
      }
      std::vector<std::string> why;
      bool matched = false;
      for (const auto* w : ws) {
        if (const auto reason = incompatibility(w->type, w->qos, r->type, r->qos)) {
          why.push_back("writer on " + where(*w) + ": " + *reason);
        } else {
          matched = true;
        }
      }
      if (!matched) {
        for (const auto& y : why) {
          row.problems.push_back("reader on " + where(*r) + " matches no writer; " + y);
        }
      }
    }
    for (const auto* w : ws) {
      const bool read = std::any_of(rs.begin(), rs.end(), [&](const EndpointInfo* r) {
        return !incompatibility(w->type, w->qos, r->type, r->qos);
      });
      if (read) continue;
      const auto* p = c.view->participant(w->participant);
      if (p != nullptr && p->ptgraph && row.ptgraph) {
        row.notes.push_back("writer on " + where(*w) + ": no reader yet (kept for observers)");
      } else {
        row.problems.push_back("writer on " + where(*w) + ": nobody reads it");
      }
    }
    rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const TopicRow& a, const TopicRow& b) {
    if (a.ptgraph != b.ptgraph) return a.ptgraph;
    return a.dds_topic < b.dds_topic;
  });
  return rows;
}

std::string format_topics(const std::vector<TopicRow>& rows, bool as_json) {
  std::string out;
  const auto endpoints_json = [](const std::vector<EndpointRow>& es) {
    std::string s = "[";
    for (const auto& e : es) {
      if (s.size() > 1) s += ", ";
      std::string line = JsonLine()
                             .text("host", e.host)
                             .text("process", e.process)
                             .text("component", e.component)
                             .text("qos", e.qos)
                             .flag("foreign", e.foreign)
                             .line();
      line.pop_back();
      s += line;
    }
    return s + "]";
  };
  if (as_json) {
    for (const auto& r : rows) {
      out += JsonLine()
                 .text("topic", r.dds_topic)
                 .text("type", r.type)
                 .text("graph_topic", r.graph_topic)
                 .flag("ptgraph", r.ptgraph)
                 .raw("writers", endpoints_json(r.writers))
                 .raw("readers", endpoints_json(r.readers))
                 .raw("problems", json::list(r.problems))
                 .raw("notes", json::list(r.notes))
                 .line();
    }
    return out;
  }
  for (const auto& r : rows) {
    out += r.dds_topic + "  " + r.type + (r.ptgraph ? "" : "  (not ptgraph's)") + "\n";
    const auto list = [&](const char* what, const std::vector<EndpointRow>& es) {
      for (const auto& e : es) {
        out += std::string("  ") + what + " " + e.host + "  " + e.process +
               (e.component.empty() ? "" : "  " + e.component) + "  [" + e.qos + "]\n";
      }
    };
    list("writer", r.writers);
    list("reader", r.readers);
    for (const auto& p : r.problems) out += "  ! " + p + "\n";
    for (const auto& n : r.notes) out += "  - " + n + "\n";
  }
  return out;
}

// ---------------------------------------------------------------- hz

std::vector<RateRow> rate_rows(const SpyContext& c, const std::string& topic) {
  std::string wanted = topic;
  if (const auto t = split_dds_topic(topic, hosts_known(c))) wanted = t->topic;
  std::vector<RateRow> rows;
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status || rec.lost) continue;
    if (c.graph != nullptr && key.first != c.graph->name) continue;
    for (const auto& comp : rec.status->components()) {
      for (const auto& port : comp.ports()) {
        if (!wanted.empty() && port.topic().to_string() != wanted) continue;
        RateRow r;
        r.graph_topic = port.topic().to_string();
        r.host = rec.host;
        r.component = comp.name().to_string();
        r.port = port.port().to_string();
        r.writer = !port.is_input();
        r.messages_per_s = port.messages_per_s();
        r.bytes_per_s = port.bytes_per_s();
        r.interval_min_ms = port.interval_min_ms();
        r.interval_max_ms = port.interval_max_ms();
        r.interval_jitter_ms = port.interval_jitter_ms();
        r.drops = port.drops();
        r.latency_p50_ms = port.latency_p50_ms();
        if (c.plan != nullptr) {
          for (const auto& tp : c.plan->topics) {
            if (tp.topic != port.topic().to_string() || tp.messages_per_second <= 0) continue;
            r.plan_messages_per_s = tp.messages_per_second;
            r.over_estimate = r.writer && r.messages_per_s > 1.5 * tp.messages_per_second;
          }
        }
        rows.push_back(std::move(r));
      }
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const RateRow& a, const RateRow& b) {
    if (a.graph_topic != b.graph_topic) return a.graph_topic < b.graph_topic;
    return a.writer > b.writer;
  });
  return rows;
}

std::string format_rates(const std::vector<RateRow>& rows, bool as_json) {
  std::string out;
  if (as_json) {
    for (const auto& r : rows) {
      out += JsonLine()
                 .text("topic", r.graph_topic)
                 .text("host", r.host)
                 .text("component", r.component)
                 .text("port", r.port)
                 .text("side", r.writer ? "writer" : "reader")
                 .number("messages_per_s", r.messages_per_s)
                 .number("bytes_per_s", r.bytes_per_s)
                 .number("interval_min_ms", r.interval_min_ms)
                 .number("interval_max_ms", r.interval_max_ms)
                 .number("interval_jitter_ms", r.interval_jitter_ms)
                 .number("drops", static_cast<double>(r.drops))
                 .number("latency_p50_ms", r.latency_p50_ms)
                 .maybe("plan_messages_per_s", r.plan_messages_per_s)
                 .flag("over_estimate", r.over_estimate)
                 .line();
    }
    return out;
  }
  Table t({"TOPIC", "SIDE", "HOST", "COMPONENT.PORT", "RATE", "MIN/MAX INTERVAL", "JITTER",
           "BANDWIDTH", "DROPS", "LATENCY P50", "PLAN"});
  for (const auto& r : rows) {
    t.add({r.graph_topic, r.writer ? "writer" : "reader", r.host, r.component + "." + r.port,
           fixed(r.messages_per_s, 1) + " Hz",
           fixed(r.interval_min_ms, 1) + "/" + fixed(r.interval_max_ms, 1) + " ms",
           fixed(r.interval_jitter_ms, 1) + " ms", fixed(mbps(r.bytes_per_s), 3) + " Mbit/s",
           std::to_string(r.drops), r.writer ? "" : fixed(r.latency_p50_ms, 1) + " ms",
           r.plan_messages_per_s
               ? fixed(*r.plan_messages_per_s, 1) + " Hz" + (r.over_estimate ? " !" : "")
               : ""});
  }
  out = t.format();
  if (std::any_of(rows.begin(), rows.end(), [](const RateRow& r) { return r.over_estimate; })) {
    out += "! more than 50% above the plan's estimate\n";
  }
  return out;
}

// ---------------------------------------------------------------- bw

Bandwidth bandwidth(const SpyContext& c) {
  Bandwidth bw;
  bw.time_ns = c.now_ns;
  std::map<std::pair<std::string, std::string>, LinkRow> links;
  const auto hosts = hosts_known(c);
  // Which hosts read each DDS topic over the LAN (discovery: their DDS readers).
  std::map<std::string, std::set<std::string>> reader_hosts;
  std::map<std::string, std::set<std::string>> reliable_reader_hosts;
  for (const auto& [guid, e] : c.view->endpoints()) {
    if (e.writer) continue;
    const auto* p = c.view->participant(e.participant);
    if (p == nullptr || !p->ptgraph || p->ptgraph->host.empty()) continue;
    reader_hosts[e.topic].insert(p->ptgraph->host);
    if (e.qos.reliable) reliable_reader_hosts[e.topic].insert(p->ptgraph->host);
  }
  const auto link = [&](const std::string& from, const std::string& to) -> LinkRow& {
    auto& l = links[{from, to}];
    l.from = from;
    l.to = to;
    return l;
  };
  std::set<std::string> up_hosts;
  for (const auto& [key, rec] : c.view->hosts()) {
    if (rec.status && !rec.lost) up_hosts.insert(rec.host);
  }
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status || rec.lost) continue;
    const std::string& graph_name = key.first;
    const std::string& from = rec.host;
    const auto send = [&](const std::string& dds, const std::string& label, double bytes_per_s,
                          double messages_per_s) {
      for (const auto& to : reader_hosts[dds]) {
        if (to == from) continue;
        auto& l = link(from, to);
        l.payload_mbps += mbps(bytes_per_s);
        const double each = messages_per_s > 0 ? bytes_per_s / messages_per_s : 0;
        l.wire_mbps += mbps(messages_per_s * wire_bytes(each));
        if (reliable_reader_hosts[dds].contains(to)) {
          const double heartbeats = std::min(kHeartbeatsPerSecond, messages_per_s);
          l.wire_mbps += mbps(heartbeats * kHeartbeatWireBytes);
          link(to, from).wire_mbps += mbps(heartbeats * kAcknackWireBytes);
        }
        if (!label.empty() &&
            std::find(l.topics.begin(), l.topics.end(), label) == l.topics.end()) {
          l.topics.push_back(label);
        }
      }
    };
    for (const auto& comp : rec.status->components()) {
      for (const auto& port : comp.ports()) {
        if (port.is_input()) continue;
        send(graph::dds_topic_name(graph_name, port.topic().to_string()), port.topic().to_string(),
             port.bytes_per_s(), port.messages_per_s());
      }
    }
    // The runtime's own topics: this host's status and heartbeats to every other host.
    const auto status_bytes = static_cast<double>(rec.status_bytes);
    const auto heartbeat_bytes = static_cast<double>(rec.heartbeat_bytes);
    send(graph::status_topic_name(graph_name), "", status_bytes * kStatusPerSecond,
         kStatusPerSecond);
    send(graph::heartbeat_topic_name(graph_name), "", heartbeat_bytes * kHeartbeatPerSecond,
         kHeartbeatPerSecond);
    // Discovery: this host's announcements to every other host up.
    for (const auto& to : up_hosts) {
      if (to == from) continue;
      const double discovered = to == c.spy_host ? 2 : 1;  // its participant, and the spy's
      link(from, to).wire_mbps +=
          mbps((kProbedPortsPerPeer + discovered) * kSpdpWireBytes / kSpdpPeriodS);
    }
    if (!c.spy_host.empty() && c.spy_host != from) {
      auto& l = link(from, c.spy_host);
      l.payload_mbps +=
          mbps(status_bytes * kStatusPerSecond + heartbeat_bytes * kHeartbeatPerSecond);
      l.wire_mbps += mbps(kStatusPerSecond * wire_bytes(status_bytes) +
                          kHeartbeatPerSecond * wire_bytes(heartbeat_bytes) +
                          (kStatusPerSecond + kHeartbeatPerSecond) * kHeartbeatWireBytes);
      if (std::find(l.topics.begin(), l.topics.end(), "(to the spy)") == l.topics.end()) {
        l.topics.push_back("(to the spy)");
      }
      link(c.spy_host, from).wire_mbps += mbps(kSpyToHostWireBytesPerSecond);
    }
  }
  // What the readers got: the inputs of the receiving host, one figure per topic.
  for (auto& [pair, l] : links) {
    for (const auto& [key, rec] : c.view->hosts()) {
      if (rec.host != l.to || !rec.status) continue;
      double bytes = 0;
      for (const auto& topic : l.topics) {
        double most = 0;
        for (const auto& comp : rec.status->components()) {
          for (const auto& port : comp.ports()) {
            if (port.is_input() && port.topic().to_string() == topic)
              most = std::max(most, port.bytes_per_s());
          }
        }
        bytes += most;
      }
      l.received_mbps = mbps(bytes);
    }
    if (c.plan != nullptr) {
      for (const auto& pl : c.plan->links) {
        if (pl.from == l.from && pl.to == l.to) l.plan_mbps = pl.mbit_per_second;
      }
      l.over_estimate = l.plan_mbps && l.payload_mbps > 1.5 * *l.plan_mbps;
    }
    bw.lan_wire_mbps += l.wire_mbps;
    bw.links.push_back(l);
  }
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status || rec.lost) continue;
    HostTraffic h;
    h.host = rec.host;
    for (const auto& comp : rec.status->components()) {
      for (const auto& port : comp.ports()) {
        if (port.is_input()) continue;
        const double m = mbps(port.bytes_per_s());
        h.written_mbps += m;
        if (m > h.heaviest_mbps) {
          h.heaviest_mbps = m;
          h.heaviest_topic = port.topic().to_string();
        }
      }
    }
    for (const auto& l : bw.links) {
      if (l.from == h.host) h.lan_payload_mbps += l.payload_mbps;
    }
    bw.hosts.push_back(std::move(h));
  }
  if (c.plan != nullptr) {
    bw.budget_mbps = c.plan->budget_mbit_per_second;
    bw.over_budget = bw.lan_wire_mbps > *bw.budget_mbps;
  }
  std::sort(bw.links.begin(), bw.links.end(),
            [](const LinkRow& a, const LinkRow& b) { return a.wire_mbps > b.wire_mbps; });
  return bw;
}

std::string format_bandwidth(const Bandwidth& bw, bool as_json) {
  std::string out;
  if (as_json) {
    for (const auto& l : bw.links) {
      out += JsonLine()
                 .text("from", l.from)
                 .text("to", l.to)
                 .number("payload_mbps", l.payload_mbps)
                 .number("wire_mbps", l.wire_mbps)
                 .maybe("received_mbps", l.received_mbps)
                 .maybe("plan_mbps", l.plan_mbps)
                 .flag("over_estimate", l.over_estimate)
                 .raw("topics", json::list(l.topics))
                 .line();
    }
    for (const auto& h : bw.hosts) {
      out += JsonLine()
                 .text("host", h.host)
                 .number("written_mbps", h.written_mbps)
                 .number("lan_payload_mbps", h.lan_payload_mbps)
                 .text("heaviest_topic", h.heaviest_topic)
                 .number("heaviest_mbps", h.heaviest_mbps)
                 .line();
    }
    out += JsonLine()
               .text("total", "lan")
               .integer("time_ns", bw.time_ns)
               .number("wire_mbps", bw.lan_wire_mbps)
               .maybe("budget_mbps", bw.budget_mbps)
               .flag("over_budget", bw.over_budget)
               .line();
    return out;
  }
  Table t({"FROM", "TO", "PAYLOAD", "ON THE WIRE", "RECEIVED", "PLAN", "TOPICS"});
  for (const auto& l : bw.links) {
    std::string topics;
    for (const auto& x : l.topics) topics += (topics.empty() ? "" : " ") + x;
    t.add({l.from, l.to, fixed(l.payload_mbps, 3) + " Mbit/s", fixed(l.wire_mbps, 3) + " Mbit/s",
           l.received_mbps ? fixed(*l.received_mbps, 3) + " Mbit/s" : "",
           l.plan_mbps ? fixed(*l.plan_mbps, 3) + " Mbit/s" + (l.over_estimate ? " !" : "") : "",
           topics});
  }
  out = t.format();
  Table in_host({"HOST", "WRITTEN", "OF IT TO THE LAN", "HEAVIEST TOPIC"});
  for (const auto& h : bw.hosts) {
    in_host.add({h.host, fixed(h.written_mbps, 3) + " Mbit/s",
                 fixed(h.lan_payload_mbps, 3) + " Mbit/s",
                 h.heaviest_topic + " " + fixed(h.heaviest_mbps, 3) + " Mbit/s"});
  }
  if (!bw.hosts.empty()) out += "\n" + in_host.format() + "\n";
  out += "LAN " + fixed(bw.lan_wire_mbps, 3) + " Mbit/s on the wire" +
         (bw.budget_mbps ? " of a " + fixed(*bw.budget_mbps, 0) + " Mbit/s budget" : "") +
         (bw.over_budget ? ": OVER BUDGET" : "") + "\n";
  if (std::any_of(bw.links.begin(), bw.links.end(),
                  [](const LinkRow& l) { return l.over_estimate; })) {
    out += "! more than 50% above the plan's estimate\n";
  }
  return out;
}

// ---------------------------------------------------------------- check

std::vector<Finding> check_rig(const SpyContext& c) {
  std::vector<Finding> f;
  const auto broken = [&](std::string subject, std::string what) {
    f.push_back({Finding::Severity::kBroken, std::move(subject), std::move(what)});
  };
  const auto degraded = [&](std::string subject, std::string what) {
    f.push_back({Finding::Severity::kDegraded, std::move(subject), std::move(what)});
  };
  const auto& hosts = c.view->hosts();
  std::vector<std::string> graphs;
  if (c.graph != nullptr) {
    graphs.push_back(c.graph->name);
  } else {
    graphs = c.view->graphs();
  }
  // Hosts and their components.
  for (const auto& g : graphs) {
    std::vector<std::string> expected;
    if (c.graph != nullptr) {
      expected = c.graph->hosts;
    } else {
      for (const auto& [key, rec] : hosts) {
        if (key.first == g) expected.push_back(key.second);
      }
    }
    for (const auto& h : expected) {
      const auto it = hosts.find({g, h});
      if (it == hosts.end() || (it->second.heartbeat_received_ns == 0 && !it->second.status)) {
        broken("host " + h, "no heartbeat or status heard");
        continue;
      }
      const auto& rec = it->second;
      if (rec.lost) {
        broken("host " + h, "lost since " + clock_time(rec.lost_since_ns) + " (no heartbeat for " +
                                fixed(static_cast<double>(c.now_ns - rec.lost_since_ns) / 1e9, 1) +
                                " s)");
        continue;
      }
      if (rec.joining) degraded("host " + h, "still joining the run");
      if (!rec.status) continue;
      const auto& s = *rec.status;
      if (std::abs(s.clock_offset_ms()) > c.max_clock_offset_ms) {
        degraded("host " + h, "clock " + fixed(s.clock_offset_ms(), 1) +
                                  " ms off the master's, above the " +
                                  fixed(c.max_clock_offset_ms, 0) + " ms limit");
      }
      if (c.graph != nullptr) {
        for (const auto& comp : c.graph->components) {
          if (comp.host != h) continue;
          const auto found =
              std::find_if(s.components().begin(), s.components().end(),
                           [&](const auto& x) { return x.name().to_string() == comp.name; });
          if (found != s.components().end()) continue;
          if (comp.contract != nullptr && !comp.contract->runnable()) {
            f.push_back({Finding::Severity::kNote, "component " + comp.name,
                         "not built in this build (" + comp.contract->not_runnable_reason() +
                             "): host " + h + " runs without it"});
          } else {
            broken("component " + comp.name, "not running on host " + h);
          }
        }
      }
      for (const auto& comp : s.components()) {
        const std::string subject = "component " + comp.name().to_string() + " on " + h;
        if (comp.state() == msg::ComponentState::COMPONENT_FAILED) {
          broken(subject, "failed" + (comp.last_error().to_string().empty()
                                          ? std::string()
                                          : ": " + std::string(comp.last_error().to_string())));
        } else if (comp.state() == msg::ComponentState::COMPONENT_STARTING) {
          degraded(subject, "still starting");
        }
        if (comp.restarts() > 0) {
          degraded(subject, "restarted " + std::to_string(comp.restarts()) + " time(s)");
        }
      }
    }
  }
  // Versions and graph files.
  for (const auto& r : host_rows(c)) {
    if (r.differs) {
      degraded("host " + r.host, "runs version " + r.version + ", graph files " + r.graph_hash +
                                     ": unlike the other hosts of graph " + r.graph);
    }
  }
  // Participants and writers.
  const auto heavy = c.heavy_types();
  const auto known = hosts_known(c);
  for (const auto& [guid, p] : c.view->participants()) {
    if (p.is_self || !p.alive) continue;
    if (!p.ptgraph) {
      const std::string m = machine_of(p, nullptr);
      degraded("participant " + guid_prefix_hex(guid),
               "not ptgraph's: " + p.vendor() + (m.empty() ? "" : " on " + m) +
                   (p.process.empty() ? "" : ", " + process_label(&p)));
    }
  }
  for (const auto& [guid, e] : c.view->endpoints()) {
    const auto* p = c.view->participant(e.participant);
    if (!e.writer) continue;
    const std::string where = "host " + host_label(c, p) + " (" + process_label(p) + ")";
    if (heavy.contains(short_type(e.type))) {
      broken("topic " + e.topic,
             "heavy type " + short_type(e.type) + " on the LAN, written on " + where);
    }
    if (c.graph == nullptr || p == nullptr || !p->ptgraph) continue;
    const auto t = split_dds_topic(e.topic, known);
    if (!t || t->graph != c.graph->name) continue;
    const auto topic = c.graph->topics.find(t->topic);
    bool declared = false;
    if (topic != c.graph->topics.end()) {
      for (const auto& w : topic->second.writers) {
        declared = declared || c.graph->components[w.component].host == p->ptgraph->host;
      }
    }
    if (!declared)
      degraded("topic " + e.topic, "written on " + where + ", which the graph does not say");
  }
  for (const auto& r : topic_rows(c)) {
    for (const auto& problem : r.problems) {
      if (problem.find("matches no writer") != std::string::npos)
        degraded("topic " + r.dds_topic, problem);
    }
  }
  return f;
}

std::string format_findings(const std::vector<Finding>& findings, bool as_json,
                            std::int64_t now_ns) {
  std::string out;
  for (const auto& x : findings) {
    const char* level = x.severity == Finding::Severity::kBroken     ? "broken"
                        : x.severity == Finding::Severity::kDegraded ? "degraded"
                                                                     : "note";
    if (as_json) {
      out +=
          JsonLine().text("severity", level).text("subject", x.subject).text("what", x.what).line();
    } else {
      out += std::string(level) + ": " + x.subject + ": " + x.what + "\n";
    }
  }
  const int status = check_exit_status(findings);
  const char* verdict = status == 0 ? "healthy" : status == 3 ? "degraded" : "broken";
  if (as_json) {
    out += JsonLine()
               .text("verdict", verdict)
               .integer("status", status)
               .integer("findings", static_cast<std::int64_t>(findings.size()))
               .integer("time_ns", now_ns)
               .line();
  } else {
    out += std::string(verdict) + "\n";
  }
  return out;
}

int check_exit_status(const std::vector<Finding>& findings) {
  int status = 0;
  for (const auto& x : findings) {
    if (x.severity == Finding::Severity::kNote) continue;
    status = std::max(status, x.severity == Finding::Severity::kBroken ? 4 : 3);
  }
  return status;
}

// ---------------------------------------------------------------- echo

std::optional<EchoTarget> echo_target(const SpyContext& c, const std::string& topic,
                                      const std::string& machine, std::string& error) {
  EchoTarget t;
  const auto known = hosts_known(c);
  std::vector<std::string> candidates;
  if (c.graph != nullptr) candidates.push_back(graph::dds_topic_name(c.graph->name, topic));
  candidates.push_back(topic);
  for (const auto& g : c.view->graphs()) candidates.push_back(graph::dds_topic_name(g, topic));
  const auto heavy = c.heavy_types();
  for (const auto& name : candidates) {
    for (const auto& [guid, e] : c.view->endpoints()) {
      if (e.topic != name || !e.writer) continue;
      if (t.dds_topic.empty()) {
        t.dds_topic = name;
        t.type = e.type;
        t.qos = e.qos;
      }
      if (e.topic != t.dds_topic) continue;
      const auto* p = c.view->participant(e.participant);
      const auto* rec = p != nullptr ? c.view->host_of(*p) : nullptr;
      t.writer_hosts.push_back(host_label(c, p));
      const std::string m = p != nullptr ? machine_name(machine_of(*p, rec)) : "";
      // Network namespaces share one host name: the spy's own host, when known, decides.
      const bool here = c.spy_host.empty() ? m == machine : host_label(c, p) == c.spy_host;
      if (heavy.contains(short_type(e.type)) && !here) {
        t.refusal = short_type(e.type) + " is a heavy type and its writer runs on " +
                    (m.empty() ? "another machine" : m) + " (host " + host_label(c, p) +
                    "): the spy never pulls it across the LAN; read it on that host";
      }
    }
    if (!t.dds_topic.empty()) break;
  }
  // A heavy topic of a graph host never reaches the LAN at all: the status knows it.
  std::string graph_topic = topic;
  if (const auto split = split_dds_topic(topic, known)) graph_topic = split->topic;
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status) continue;
    for (const auto& comp : rec.status->components()) {
      for (const auto& port : comp.ports()) {
        if (port.topic().to_string() != graph_topic || port.is_input()) continue;
        const double size =
            port.messages_per_s() > 0 ? port.bytes_per_s() / port.messages_per_s() : 0;
        t.metadata += "written by " + comp.name().to_string() + "." + port.port().to_string() +
                      " on host " + rec.host + ": " + fixed(port.messages_per_s(), 1) + " Hz, " +
                      fixed(size / 1024, 1) + " KiB a message, " + std::to_string(port.messages()) +
                      " since start\n";
        if (t.dds_topic.empty() && c.graph != nullptr) {
          const auto gt = c.graph->topics.find(graph_topic);
          if (gt != c.graph->topics.end() && heavy.contains(gt->second.type)) {
            t.dds_topic = graph::dds_topic_name(key.first, graph_topic, rec.host);
            t.type = "ptg::msg::" + gt->second.type;
            t.heavy = true;
            t.writer_hosts.push_back(rec.host);
            t.refusal = gt->second.type + " is a heavy type: it never leaves host " + rec.host +
                        " (" + machine_name(rec.status->machine().to_string()) +
                        "): the spy shows its rate and size from that host's status";
          }
        }
      }
    }
  }
  if (t.dds_topic.empty()) {
    error = "no writer of topic '" + topic + "' has been discovered";
    if (c.graph != nullptr && !c.graph->topics.contains(topic)) {
      error += ", and graph " + c.graph->name + " has no such topic";
    }
    return std::nullopt;
  }
  t.heavy = t.heavy || heavy.contains(short_type(t.type));
  return t;
}

// ---------------------------------------------------------------- top

const char* top_sort_name(TopSort sort) {
  switch (sort) {
    case TopSort::kHost:
      return "host";
    case TopSort::kCpu:
      return "cpu";
    case TopSort::kRate:
      return "rate";
    case TopSort::kLatency:
      return "latency";
    case TopSort::kDrops:
      return "drops";
  }
  return "host";
}

std::vector<TopRow> TopModel::rows(const SpyContext& c, TopSort sort,
                                   const std::string& host_filter) {
  std::vector<TopRow> rows;
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status || (!host_filter.empty() && rec.host != host_filter)) continue;
    const auto& s = *rec.status;
    for (const auto& comp : s.components()) {
      TopRow r;
      r.host = rec.host;
      r.component = comp.name().to_string();
      r.type = comp.type().to_string();
      switch (comp.state()) {
        case msg::ComponentState::COMPONENT_STARTING:
          r.state = "starting";
          break;
        case msg::ComponentState::COMPONENT_RUNNING:
          r.state = "running";
          break;
        case msg::ComponentState::COMPONENT_FAILED:
          r.state = "failed";
          break;
        case msg::ComponentState::COMPONENT_STOPPED:
          r.state = "stopped";
          break;
      }
      if (rec.lost) r.state = "lost";
      r.restarts = comp.restarts();
      for (const auto& port : comp.ports()) {
        (port.is_input() ? r.in_per_s : r.out_per_s) += port.messages_per_s();
        r.drops += port.drops();
        if (port.is_input()) {
          r.latency_p50_ms = std::max(r.latency_p50_ms, port.latency_p50_ms());
          r.latency_p99_ms = std::max(r.latency_p99_ms, port.latency_p99_ms());
        }
      }
      auto& seen = seen_[{rec.host, r.component}];
      const std::int64_t stamp = s.header().stamp_ns();
      if (stamp > seen.status_ns) {
        if (seen.status_ns != 0 && comp.cpu_time_s() >= seen.cpu_time_s) {
          seen.percent = 100 * (comp.cpu_time_s() - seen.cpu_time_s) /
                         (static_cast<double>(stamp - seen.status_ns) / 1e9);
        }
        seen.cpu_time_s = comp.cpu_time_s();
        seen.status_ns = stamp;
      }
      r.cpu_percent = seen.percent;
      rows.push_back(std::move(r));
    }
  }
  const auto key = [sort](const TopRow& r) -> double {
    switch (sort) {
      case TopSort::kCpu:
        return r.cpu_percent.value_or(-1);
      case TopSort::kRate:
        return r.in_per_s + r.out_per_s;
      case TopSort::kLatency:
        return r.latency_p99_ms;
      case TopSort::kDrops:
        return static_cast<double>(r.drops);
      case TopSort::kHost:
        return 0;
    }
    return 0;
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const TopRow& a, const TopRow& b) {
    if (sort == TopSort::kHost) {
      return std::tie(a.host, a.component) < std::tie(b.host, b.component);
    }
    return key(a) > key(b);
  });
  return rows;
}

std::string format_top(const SpyContext& c, const std::vector<TopRow>& rows, const Bandwidth& bw,
                       TopSort sort, const std::string& host_filter) {
  std::string out = "ptgraph spy top  " + clock_time(c.now_ns) + " UTC";
  if (c.graph != nullptr) out += "  graph " + c.graph->name;
  out += "\n";
  Table hosts({"HOST", "STATE", "CLOCK", "CPU", "RSS", "HEARD"});
  for (const auto& h : host_rows(c)) {
    if (h.role != "host") continue;
    const auto it = c.view->hosts().find({h.graph, h.host});
    const auto* status = it != c.view->hosts().end() && it->second.status
                             ? &*it->second.status
                             : static_cast<const msg::HostStatus*>(nullptr);
    std::string clock = h.clock_offset_ms ? (*h.clock_offset_ms >= 0 ? "+" : "") +
                                                fixed(*h.clock_offset_ms, 1) + " ms"
                                          : "";
    if (h.clock_jitter_ms) clock += " ±" + fixed(*h.clock_jitter_ms, 1);
    if (h.clock_over_limit) clock += " !";
    hosts.add({h.host, h.state, clock, status ? fixed(status->cpu_percent(), 1) + "%" : "",
               status ? fixed(static_cast<double>(status->rss_bytes()) / 1e6, 0) + " MB" : "",
               h.heard_s_ago ? fixed(*h.heard_s_ago, 1) + " s" : ""});
  }
  out += hosts.format();
  out += "LAN " + fixed(bw.lan_wire_mbps, 2) + " Mbit/s";
  if (bw.budget_mbps) {
    out += " of " + fixed(*bw.budget_mbps, 0) + " (" +
           fixed(100 * bw.lan_wire_mbps / *bw.budget_mbps, 1) + "%)" +
           (bw.over_budget ? " OVER BUDGET" : "");
  }
  for (const auto& l : bw.links) {
    out += "  " + l.from + ">" + l.to + " " + fixed(l.wire_mbps, 2) + (l.over_estimate ? "!" : "");
  }
  out += "\n\n";
  Table t({"HOST", "COMPONENT", "TYPE", "STATE", "CPU", "IN/S", "OUT/S", "DROPS", "P50 MS",
           "P99 MS", "RESTARTS"});
  for (const auto& r : rows) {
    t.add({r.host, r.component, r.type, r.state,
           r.cpu_percent ? fixed(*r.cpu_percent, 1) + "%" : "-", fixed(r.in_per_s, 1),
           fixed(r.out_per_s, 1), std::to_string(r.drops),
           r.in_per_s > 0 ? fixed(r.latency_p50_ms, 1) : "-",
           r.in_per_s > 0 ? fixed(r.latency_p99_ms, 1) : "-", std::to_string(r.restarts)});
  }
  out += t.format();
  out += std::string("sorted by ") + top_sort_name(sort) +
         (host_filter.empty() ? "" : ", host " + host_filter) + "\n";
  return out;
}

}  // namespace ptg::spy
