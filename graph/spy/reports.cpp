#include "graph/spy/reports.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>
#include <tuple>

#include "graph/model/wire_names.hpp"
#include "graph/spy/report_text.hpp"

namespace ptg::spy {

using namespace detail;  // NOLINT(google-build-using-namespace): this library's own helpers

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

}  // namespace ptg::spy
