// The graph's clock: wall time (CLOCK_REALTIME, so stamps from different hosts compare), or a
// simulated clock that starts at a given wall instant and runs `speed` times faster. Every
// process of a `--local` run gets the same origin and speed, so their stamps agree while the
// sources run faster than real time (accuracy tests use it).
#pragma once

#include <chrono>
#include <cstdint>

namespace ptg::runtime {

std::int64_t wall_now_ns();

class GraphClock {
 public:
  GraphClock() = default;  // wall time
  // Throws std::invalid_argument unless 0 < speed <= 1000.
  static GraphClock simulated(double speed, std::int64_t origin_wall_ns);
  // Wall time with a run origin shared by every host of a run (`ptgraph run --clock-origin`).
  static GraphClock wall(std::int64_t origin_wall_ns);

  std::int64_t now_ns() const;
  // How long a span of graph time lasts on the wall.
  std::chrono::nanoseconds wall_duration(std::chrono::nanoseconds graph) const;
  bool is_simulated() const { return simulated_; }
  double speed() const { return speed_; }
  // When the run started, the same on every host of a `--local` run; 0 when not given.
  std::int64_t origin_wall_ns() const { return origin_wall_ns_; }

 private:
  bool simulated_ = false;
  double speed_ = 1;
  std::int64_t origin_wall_ns_ = 0;
};

}  // namespace ptg::runtime
