#include "graph/runtime/status_table.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "graph/model/json.hpp"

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

std::string format_status_json(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                               std::int64_t lost_after_ns) {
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
    out +=
        field("host", str(s.host())) + ", " + field("graph", str(s.graph())) + ", " +
        field("up", age > lost_after_ns ? "false" : "true") + ", " +
        field("age_s", num(static_cast<double>(age) * 1e-9)) + ", " +
        field("clock_offset_ms", num(s.clock_offset_ms())) + ", " +
        field("clock_warning", std::fabs(s.clock_offset_ms()) > kClockWarnMs ? "true" : "false") +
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
