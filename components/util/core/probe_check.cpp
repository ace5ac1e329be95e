#include "components/util/core/probe_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ptg::util {

namespace {
constexpr std::size_t kReservoir = 4096;

std::int64_t quantile(std::vector<std::int64_t> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::llround(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

bool ProbeCheck::mark_seen(Stream& s, std::uint64_t index) {
  // The range starting after `index`, and the one before it.
  auto next = s.seen.upper_bound(index);
  if (next != s.seen.begin()) {
    auto prev = std::prev(next);
    if (index < prev->second) return false;  // inside [begin, end)
    if (index == prev->second) {
      prev->second = index + 1;
      if (next != s.seen.end() && next->first == prev->second) {
        prev->second = next->second;
        s.seen.erase(next);
      }
      return true;
    }
  }
  if (next != s.seen.end() && next->first == index + 1) {
    const auto end = next->second;
    s.seen.erase(next);
    s.seen.emplace(index, end);
    return true;
  }
  s.seen.emplace(index, index + 1);
  return true;
}

void ProbeCheck::add(const std::string& source, std::uint64_t index, std::int64_t latency_ns) {
  ++total_;
  auto& s = streams_[source];
  if (s.received == 0) {
    s.first = s.highest = index;
  } else if (index < s.highest) {
    ++s.out_of_order;
  }
  if (!mark_seen(s, index)) {
    ++s.duplicates;
    return;
  }
  ++s.received;
  s.first = std::min(s.first, index);
  s.highest = std::max(s.highest, index);
  s.latency_max_ns = std::max(s.latency_max_ns, latency_ns);
  ++s.latency_count;
  if (s.latencies_ns.size() < kReservoir) {
    s.latencies_ns.push_back(latency_ns);
  } else {
    // Reservoir sampling keeps a uniform sample of all latencies in bounded memory.
    reservoir_state_ = reservoir_state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    const auto slot = (reservoir_state_ >> 11U) % s.latency_count;
    if (slot < kReservoir) s.latencies_ns[slot] = latency_ns;
  }
}

std::vector<StreamReport> ProbeCheck::report() const {
  std::vector<StreamReport> out;
  for (const auto& [name, s] : streams_) {
    StreamReport r;
    r.source = name;
    r.received = s.received;
    r.first_index = s.first;
    r.last_index = s.highest;
    r.missing = s.received == 0 ? 0 : (s.highest - s.first + 1) - s.received;
    r.duplicates = s.duplicates;
    r.out_of_order = s.out_of_order;
    r.latency_p50_ns = quantile(s.latencies_ns, 0.5);
    r.latency_p99_ns = quantile(s.latencies_ns, 0.99);
    r.latency_max_ns = s.latency_max_ns;
    out.push_back(r);
  }
  return out;
}

std::string to_yaml(const std::vector<StreamReport>& reports) {
  std::string out = "streams:\n";
  char line[512];
  for (const auto& r : reports) {
    std::snprintf(
        line, sizeof line,
        "  - source: %s\n    received: %llu\n    first_index: %llu\n"
        "    last_index: %llu\n    missing: %llu\n    duplicates: %llu\n"
        "    out_of_order: %llu\n    complete_in_order: %s\n"
        "    latency_p50_ms: %.3f\n    latency_p99_ms: %.3f\n    latency_max_ms: %.3f\n",
        r.source.c_str(), static_cast<unsigned long long>(r.received),
        static_cast<unsigned long long>(r.first_index),
        static_cast<unsigned long long>(r.last_index), static_cast<unsigned long long>(r.missing),
        static_cast<unsigned long long>(r.duplicates),
        static_cast<unsigned long long>(r.out_of_order), r.complete_in_order() ? "true" : "false",
        static_cast<double>(r.latency_p50_ns) / 1e6, static_cast<double>(r.latency_p99_ns) / 1e6,
        static_cast<double>(r.latency_max_ns) / 1e6);
    out += line;
  }
  return out;
}

}  // namespace ptg::util
