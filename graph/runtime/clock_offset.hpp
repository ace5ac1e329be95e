// A host's clock offset to the master, from timestamped exchanges (NTP's on-wire method): the
// master's heartbeat leaves at t1 (master clock), reaches the host at t2 (host clock), the
// host's answer leaves at t3 (host clock) and is back at t4 (master clock). For each exchange
// offset = ((t2 - t1) + (t3 - t4)) / 2 and delay = (t4 - t1) - (t3 - t2); the estimate is the
// offset of the exchange with the least delay among the last N, the one least disturbed by
// queueing. Seed 004 needs clocks within 33 ms (one frame at 30 fps): above that, warn.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include <optional>
#include "graph/model/clock_limit.hpp"

namespace ptg::runtime {

struct ClockEstimate {
  std::int64_t offset_ns = 0;  // host clock - master clock
  std::int64_t delay_ns = 0;   // round trip of the exchange it rests on
  std::size_t samples = 0;
  std::int64_t jitter_ns = 0;  // standard deviation of the offsets in the window
};

class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(std::size_t window = 32,
                                std::int64_t warn_above_ns = static_cast<std::int64_t>(
                                    graph::kDefaultMaxClockOffsetMs * 1'000'000))
      : window_(window == 0 ? 1 : window), warn_above_ns_(warn_above_ns) {}

  // Exchanges with t4 < t1 or t3 < t2 (a clock jump) are refused and counted.
  bool add(std::int64_t t1, std::int64_t t2, std::int64_t t3, std::int64_t t4);

  std::optional<ClockEstimate> estimate() const;
  // True when the estimate's offset is beyond the limit by more than its own uncertainty.
  bool warning() const;
  std::uint64_t refused() const { return refused_; }

 private:
  struct Exchange {
    std::int64_t offset_ns;
    std::int64_t delay_ns;
  };
  std::size_t window_;
  std::int64_t warn_above_ns_;
  std::deque<Exchange> exchanges_;
  std::uint64_t refused_ = 0;
};

}  // namespace ptg::runtime
