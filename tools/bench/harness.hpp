// A plain benchmark harness: each case runs repeatedly for a time budget, the table prints the
// median, the 90th percentile and the ratio to the table's reference case, measured side by side
// in the same process. Figures, never assertions: tests do not time anything.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace ptg::bench {

// Keeps the optimiser from removing work whose result is otherwise unused.
template <class T>
void keep(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

struct Measurement {
  std::string name;
  double median_us = 0;
  double p90_us = 0;
  std::size_t runs = 0;
  std::size_t bytes = 0;  // per run, for throughput; 0 if not meaningful
};

inline Measurement measure(std::string name, const std::function<void()>& run,
                           std::size_t bytes = 0,
                           std::chrono::milliseconds budget = std::chrono::milliseconds(400)) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < 3; ++i) run();  // warm caches and allocators
  std::vector<double> us;
  const auto end = Clock::now() + budget;
  while (Clock::now() < end || us.size() < 5) {
    const auto t0 = Clock::now();
    run();
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  return {std::move(name), us[us.size() / 2], us[us.size() * 9 / 10], us.size(), bytes};
}

// The first row is the reference the ratios refer to.
inline void print_table(const std::string& title, const std::vector<Measurement>& rows) {
  std::printf("\n%s\n", title.c_str());
  std::printf("  %-52s %12s %12s %8s %10s %8s\n", "case", "median us", "p90 us", "x ref", "MB/s",
              "runs");
  const double ref = rows.empty() ? 1.0 : rows.front().median_us;
  for (const auto& r : rows) {
    const double mbps = r.bytes != 0 ? static_cast<double>(r.bytes) / r.median_us : 0.0;
    std::printf("  %-52s %12.2f %12.2f %8.2f %10.0f %8zu\n", r.name.c_str(), r.median_us, r.p90_us,
                r.median_us / ref, mbps, r.runs);
  }
}

}  // namespace ptg::bench
