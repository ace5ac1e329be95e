#include "graph/runtime/clock_offset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace ptg::runtime {

bool ClockOffsetEstimator::add(std::int64_t t1, std::int64_t t2, std::int64_t t3, std::int64_t t4) {
  if (t4 < t1 || t3 < t2) {
    ++refused_;
    return false;
  }
  const std::int64_t delay = (t4 - t1) - (t3 - t2);
  if (delay < 0) {  // the host's turnaround is longer than the whole round trip: a jump
    ++refused_;
    return false;
  }
  exchanges_.push_back({((t2 - t1) + (t3 - t4)) / 2, delay});
  while (exchanges_.size() > window_) exchanges_.pop_front();
  return true;
}

std::optional<ClockEstimate> ClockOffsetEstimator::estimate() const {
  if (exchanges_.empty()) return std::nullopt;
  const auto best = std::min_element(
      exchanges_.begin(), exchanges_.end(),
      [](const Exchange& a, const Exchange& b) { return a.delay_ns < b.delay_ns; });
  double mean = 0;
  for (const auto& e : exchanges_) mean += static_cast<double>(e.offset_ns);
  mean /= static_cast<double>(exchanges_.size());
  double variance = 0;
  for (const auto& e : exchanges_) {
    const double d = static_cast<double>(e.offset_ns) - mean;
    variance += d * d;
  }
  variance /= static_cast<double>(exchanges_.size());
  return ClockEstimate{best->offset_ns, best->delay_ns, exchanges_.size(),
                       static_cast<std::int64_t>(std::sqrt(variance))};
}

bool ClockOffsetEstimator::warning() const {
  const auto e = estimate();
  // The true offset lies within +- delay/2 of the estimate.
  return e && std::llabs(e->offset_ns) - e->delay_ns / 2 > warn_above_ns_;
}

}  // namespace ptg::runtime
