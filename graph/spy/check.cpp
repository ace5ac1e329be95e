#include "graph/spy/reports.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "graph/model/wire_names.hpp"
#include "graph/spy/report_text.hpp"

namespace ptg::spy {

using namespace detail;  // NOLINT(google-build-using-namespace): this library's own helpers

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
    if (r.differs && !c.allow_mixed) {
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

}  // namespace ptg::spy
