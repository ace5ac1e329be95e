#include "graph/spy/reports.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "graph/model/wire_names.hpp"
#include "graph/spy/report_text.hpp"

namespace ptg::spy {

using namespace detail;  // NOLINT(google-build-using-namespace): this library's own helpers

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
