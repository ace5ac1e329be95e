#include "graph/runtime/status_table.hpp"

#include <cmath>
#include <cstdio>

namespace ptg::runtime {

namespace {

constexpr double kClockWarnMs = 33.0;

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

template <class... A>
std::string line(const char* format, A... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return std::string(buf) + "\n";
}

}  // namespace

std::string format_status_table(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                                std::int64_t lost_after_ns) {
  std::string out;
  for (const auto& h : hosts) {
    const auto& s = h.status;
    const double age_s = static_cast<double>(now_ns - h.received_ns) * 1e-9;
    const bool lost = now_ns - h.received_ns > lost_after_ns;
    const bool clock_warn = std::fabs(s.clock_offset_ms()) > kClockWarnMs;
    out += line("%-12s %-6s clock %+8.1f ms%s  cpu %5.1f%%  rss %6.1f MB  status %.1f s ago",
                s.host().c_str(), lost ? "LOST" : "up", s.clock_offset_ms(),
                clock_warn ? " (over 33 ms!)" : "", s.cpu_percent(),
                static_cast<double>(s.rss_bytes()) / 1e6, age_s);
    for (const auto& c : s.components()) {
      out += line("  %-20s %-24s %-8s cpu %7.2f s  errors %llu%s%s", c.name().c_str(),
                  c.type().c_str(), state_name(c.state()), c.cpu_time_s(),
                  static_cast<unsigned long long>(c.errors()),
                  c.last_error().size() == 0 ? "" : "  last: ", c.last_error().c_str());
      for (const auto& p : c.ports()) {
        out += line("    %-3s %-28s %8.1f msg/s %9.3f MB/s  drops %-6llu latency %7.2f / %7.2f ms",
                    p.is_input() ? "in" : "out", p.topic().c_str(), p.messages_per_s(),
                    p.bytes_per_s() / 1e6, static_cast<unsigned long long>(p.drops()),
                    p.latency_mean_ms(), p.latency_max_ms());
      }
    }
  }
  return out;
}

}  // namespace ptg::runtime
