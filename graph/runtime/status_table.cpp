#include "graph/runtime/status_table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "graph/model/json.hpp"

namespace ptg::runtime {

namespace {

const char* state_name(ptg::msg::ComponentState s) {
  switch (s) {
    case ptg::msg::COMPONENT_STARTING:
      return "starting";
    case ptg::msg::COMPONENT_RUNNING:
      return "running";
    case ptg::msg::COMPONENT_FAILED:
      return "FAILED";
    case ptg::msg::COMPONENT_STOPPED:
      return "stopped";
  }
  return "?";
}

// Host names in the order people count: client2 before client10.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) != 0 &&
        std::isdigit(static_cast<unsigned char>(b[j])) != 0) {
      std::size_t ei = i;
      std::size_t ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei])) != 0) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej])) != 0) ++ej;
      const auto na = a.substr(i, ei - i);
      const auto nb = b.substr(j, ej - j);
      const auto ta = na.substr(std::min(na.find_first_not_of('0'), na.size()));
      const auto tb = nb.substr(std::min(nb.find_first_not_of('0'), nb.size()));
      if (ta.size() != tb.size()) return ta.size() < tb.size();
      if (ta != tb) return ta < tb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<HostSnapshot> in_name_order(std::vector<HostSnapshot> hosts) {
  std::stable_sort(hosts.begin(), hosts.end(), [](const auto& x, const auto& y) {
    return natural_less(x.status.host().c_str(), y.status.host().c_str());
  });
  return hosts;
}

template <class... A>
std::string line(const char* format, A... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return std::string(buf) + "\n";
}

std::string full_table(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                       const StatusTableOptions& options) {
  char limit[64];
  std::snprintf(limit, sizeof limit, " (over %g ms!)", options.clock_limit_ms);
  std::string out;
  for (const auto& h : hosts) {
    const auto& s = h.status;
    const double age_s = static_cast<double>(now_ns - h.received_ns) * 1e-9;
    const bool lost = now_ns - h.received_ns > options.lost_after_ns;
    const bool clock_warn = std::fabs(s.clock_offset_ms()) > options.clock_limit_ms;
    out +=
        line("%-12s %-6s clock %+8.1f ms%s  cpu %5.1f%%  rss %6.1f MB  status %.1f s ago",
             s.host().c_str(), lost ? "LOST" : "up", s.clock_offset_ms(), clock_warn ? limit : "",
             s.cpu_percent(), static_cast<double>(s.rss_bytes()) / 1e6, age_s);
    if (s.malformed_samples() != 0) {
      out += line("  malformed samples refused: %llu",
                  static_cast<unsigned long long>(s.malformed_samples()));
    }
    for (const auto& c : s.components()) {
      std::string extra;
      if (c.restarts() != 0) extra += "  restarts " + std::to_string(c.restarts());
      if (c.ticks_skipped() != 0) extra += "  ticks skipped " + std::to_string(c.ticks_skipped());
      out += line("  %-20s %-24s %-8s cpu %7.2f s  errors %llu%s%s%s", c.name().c_str(),
                  c.type().c_str(), state_name(c.state()), c.cpu_time_s(),
                  static_cast<unsigned long long>(c.errors()), extra.c_str(),
                  c.last_error().size() == 0 ? "" : "  last: ", c.last_error().c_str());
      for (const auto& p : c.ports()) {
        if (p.is_input()) {
          out += line("    in  %-28s %8.1f msg/s %9.3f MB/s  drops %-6llu p50 %7.2f p99 %7.2f ms",
                      p.topic().c_str(), p.messages_per_s(), p.bytes_per_s() / 1e6,
                      static_cast<unsigned long long>(p.drops()), p.latency_p50_ms(),
                      p.latency_p99_ms());
        } else {
          // An output's drops are samples DDS refused (a full history of unacknowledged ones).
          out += line("    out %-28s %8.1f msg/s %9.3f MB/s  refused %llu", p.topic().c_str(),
                      p.messages_per_s(), p.bytes_per_s() / 1e6,
                      static_cast<unsigned long long>(p.drops()));
        }
      }
    }
  }
  return out;
}

// What one host's status comes to in the summary: its totals and what needs attention.
struct HostTotals {
  std::map<std::string, std::size_t> states;  // state name -> components in it
  double in_per_s = 0;
  double out_per_s = 0;
  unsigned long long drops = 0;
  double worst_p99_ms = 0;
  std::string worst_topic;
};

HostTotals totals_of(const ptg::msg::HostStatus& s) {
  HostTotals t;
  for (const auto& c : s.components()) {
    ++t.states[state_name(c.state())];
    for (const auto& p : c.ports()) {
      if (!p.is_input()) {
        t.out_per_s += p.messages_per_s();
        continue;
      }
      t.in_per_s += p.messages_per_s();
      t.drops += p.drops();
      if (p.latency_p99_ms() > t.worst_p99_ms) {
        t.worst_p99_ms = p.latency_p99_ms();
        t.worst_topic = p.topic();
      }
    }
  }
  return t;
}

std::string states_text(const HostTotals& t) {
  std::string text;
  for (const auto& [state, n] : t.states) {
    text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + state;
  }
  return text.empty() ? "none" : text;
}

std::string summary_table(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                          const StatusTableOptions& options) {
  std::string out =
      line("%-12s %-5s %9s %6s %7s  %-22s %9s %9s %6s  %s", "host", "state", "clock ms", "cpu %",
           "rss MB", "components", "in msg/s", "out msg/s", "drops", "worst input p99");
  std::vector<std::string> attention;
  std::vector<std::pair<std::string, std::uint64_t>> skipped;  // "host component", ticks
  std::size_t up = 0;
  std::size_t components = 0;
  std::size_t running = 0;
  unsigned long long drops = 0;
  double worst_p99 = 0;
  std::string worst_where;
  for (const auto& h : hosts) {
    const auto& s = h.status;
    const std::string name(s.host().c_str());
    const double age_s = static_cast<double>(now_ns - h.received_ns) * 1e-9;
    const bool lost = now_ns - h.received_ns > options.lost_after_ns;
    const bool clock_warn = std::fabs(s.clock_offset_ms()) > options.clock_limit_ms;
    const auto t = totals_of(s);
    up += lost ? 0 : 1;
    components += s.components().size();
    if (const auto it = t.states.find(state_name(ptg::msg::COMPONENT_RUNNING));
        it != t.states.end()) {
      running += it->second;
    }
    drops += t.drops;
    if (t.worst_p99_ms > worst_p99) {
      worst_p99 = t.worst_p99_ms;
      worst_where = name + ": " + t.worst_topic;
    }
    char clock[32];
    std::snprintf(clock, sizeof clock, "%+.1f%s", s.clock_offset_ms(), clock_warn ? "!" : "");
    char worst[160] = "-";
    if (!t.worst_topic.empty()) {
      std::snprintf(worst, sizeof worst, "%.1f ms %s", t.worst_p99_ms, t.worst_topic.c_str());
    }
    out +=
        line("%-12s %-5s %9s %6.1f %7.1f  %-22s %9.1f %9.1f %6llu  %s", name.c_str(),
             lost ? "LOST" : "up", clock, s.cpu_percent(), static_cast<double>(s.rss_bytes()) / 1e6,
             states_text(t).c_str(), t.in_per_s, t.out_per_s, t.drops, worst);
    if (lost)
      attention.push_back(line("  %s: LOST, its last status %.1f s ago", name.c_str(), age_s));
    if (clock_warn) {
      attention.push_back(line("  %s: clock %+.1f ms from the master, over %g ms", name.c_str(),
                               s.clock_offset_ms(), options.clock_limit_ms));
    }
    if (s.malformed_samples() != 0) {
      attention.push_back(line("  %s: %llu malformed samples refused", name.c_str(),
                               static_cast<unsigned long long>(s.malformed_samples())));
    }
    for (const auto& c : s.components()) {
      const bool bad_state = c.state() == ptg::msg::COMPONENT_FAILED;
      if (bad_state || c.errors() != 0 || c.restarts() != 0) {
        std::string what = std::string(state_name(c.state()));
        if (c.errors() != 0) what += ", errors " + std::to_string(c.errors());
        if (c.restarts() != 0) what += ", restarts " + std::to_string(c.restarts());
        if (c.ticks_skipped() != 0) what += ", ticks skipped " + std::to_string(c.ticks_skipped());
        if (c.last_error().size() != 0) what += ", last: " + std::string(c.last_error().c_str());
        attention.push_back(line("  %s: %s (%s) %s", name.c_str(), c.name().c_str(),
                                 c.type().c_str(), what.c_str()));
      } else if (c.ticks_skipped() != 0) {
        skipped.push_back({name + " " + std::string(c.name().c_str()), c.ticks_skipped()});
      }
      for (const auto& p : c.ports()) {
        if (p.drops() == 0) continue;
        attention.push_back(line("  %s: %s %s %s: %llu %s", name.c_str(), c.name().c_str(),
                                 p.is_input() ? "in" : "out", p.topic().c_str(),
                                 static_cast<unsigned long long>(p.drops()),
                                 p.is_input() ? "dropped" : "refused by DDS"));
      }
    }
  }
  const std::string where = worst_where.empty() ? "" : " (" + worst_where + ")";
  out += line(
      "%zu hosts: %zu up, %zu LOST; %zu of %zu components running; %llu input drops; "
      "worst input p99 %.1f ms%s",
      hosts.size(), up, hosts.size() - up, running, components, drops, worst_p99, where.c_str());
  // Ticks a busy host skipped are many and small at scale: one line for them all beyond three.
  std::stable_sort(skipped.begin(), skipped.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  if (skipped.size() <= 3) {
    for (const auto& [component, n] : skipped) {
      attention.push_back(
          line("  %s: ticks skipped %llu", component.c_str(), static_cast<unsigned long long>(n)));
    }
  } else {
    unsigned long long total = 0;
    for (const auto& k : skipped) total += k.second;
    attention.push_back(
        line("  ticks skipped: %llu by %zu components (most: %s %llu, %s %llu, %s %llu)", total,
             skipped.size(), skipped[0].first.c_str(),
             static_cast<unsigned long long>(skipped[0].second), skipped[1].first.c_str(),
             static_cast<unsigned long long>(skipped[1].second), skipped[2].first.c_str(),
             static_cast<unsigned long long>(skipped[2].second)));
  }
  if (attention.empty()) return out + "nothing needs attention\n";
  out += "needs attention:\n";
  for (const auto& a : attention) out += a;
  return out;
}

}  // namespace

std::string format_status_table(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                                const StatusTableOptions& options) {
  const bool summary = options.view == StatusView::kSummary ||
                       (options.view == StatusView::kAuto && hosts.size() > kFullUpToHosts);
  const auto ordered = in_name_order(hosts);
  return summary ? summary_table(ordered, now_ns, options) : full_table(ordered, now_ns, options);
}

std::string format_status_json(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                               const StatusTableOptions& options) {
  namespace json = graph::json;
  const auto field = [](const char* key, const std::string& value) {
    return json::quote(key) + ": " + value;
  };
  const auto num = [](double v) { return json::number(v); };
  const auto str = [](const auto& s) { return json::quote(std::string(s.c_str())); };
  std::string out = "{\"hosts\": [";
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    const auto& s = hosts[i].status;
    const std::int64_t age = now_ns - hosts[i].received_ns;
    out += i == 0 ? "\n  {" : ",\n  {";
    out += field("host", str(s.host())) + ", " + field("graph", str(s.graph())) + ", " +
           field("up", age > options.lost_after_ns ? "false" : "true") + ", " +
           field("age_s", num(static_cast<double>(age) * 1e-9)) + ", " +
           field("clock_offset_ms", num(s.clock_offset_ms())) + ", " +
           field("clock_warning",
                 std::fabs(s.clock_offset_ms()) > options.clock_limit_ms ? "true" : "false") +
           ", " + field("cpu_percent", num(s.cpu_percent())) + ", " +
           field("rss_bytes", num(static_cast<double>(s.rss_bytes()))) + ", " +
           field("malformed_samples", num(static_cast<double>(s.malformed_samples()))) +
           ", \"components\": [";
    for (std::size_t j = 0; j < s.components().size(); ++j) {
      const auto& c = s.components()[j];
      out += j == 0 ? "\n    {" : ",\n    {";
      out += field("name", str(c.name())) + ", " + field("type", str(c.type())) + ", " +
             field("state", json::quote(state_name(c.state()))) + ", " +
             field("cpu_time_s", num(c.cpu_time_s())) + ", " +
             field("errors", num(static_cast<double>(c.errors()))) + ", " +
             field("restarts", num(c.restarts())) + ", " +
             field("ticks_skipped", num(static_cast<double>(c.ticks_skipped()))) + ", " +
             field("last_error", str(c.last_error())) + ", \"ports\": [";
      for (std::size_t k = 0; k < c.ports().size(); ++k) {
        const auto& p = c.ports()[k];
        out += k == 0 ? "\n      {" : ",\n      {";
        out += field("port", str(p.port())) + ", " + field("topic", str(p.topic())) + ", " +
               field("direction", p.is_input() ? "\"in\"" : "\"out\"") + ", " +
               field("messages", num(static_cast<double>(p.messages()))) + ", " +
               field("messages_per_s", num(p.messages_per_s())) + ", " +
               field("bytes_per_s", num(p.bytes_per_s())) + ", " +
               field("drops", num(static_cast<double>(p.drops()))) + ", " +
               field("latency_p50_ms", num(p.latency_p50_ms())) + ", " +
               field("latency_p99_ms", num(p.latency_p99_ms())) + ", " +
               field("latency_max_ms", num(p.latency_max_ms())) + "}";
      }
      out += c.ports().empty() ? "]}" : "\n    ]}";
    }
    out += s.components().empty() ? "]}" : "\n  ]}";
  }
  out += hosts.empty() ? "]}\n" : "\n]}\n";
  return out;
}

}  // namespace ptg::runtime
