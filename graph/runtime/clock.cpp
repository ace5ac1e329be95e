#include "graph/runtime/clock.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ptg::runtime {

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

GraphClock GraphClock::simulated(double speed, std::int64_t origin_wall_ns) {
  if (!(speed > 0 && speed <= 1000)) {
    throw std::invalid_argument("clock speed " + std::to_string(speed) +
                                ": expected a factor in (0, 1000]");
  }
  GraphClock clock;
  clock.simulated_ = true;
  clock.speed_ = speed;
  clock.origin_wall_ns_ = origin_wall_ns;
  return clock;
}

GraphClock GraphClock::wall(std::int64_t origin_wall_ns) {
  GraphClock clock;
  clock.origin_wall_ns_ = origin_wall_ns;
  return clock;
}

std::int64_t GraphClock::now_ns() const {
  const std::int64_t wall = wall_now_ns();
  if (!simulated_) return wall;
  const double elapsed = static_cast<double>(wall - origin_wall_ns_);
  return origin_wall_ns_ + static_cast<std::int64_t>(std::llround(elapsed * speed_));
}

std::chrono::nanoseconds GraphClock::wall_duration(std::chrono::nanoseconds graph) const {
  if (!simulated_) return graph;
  return std::chrono::nanoseconds(
      static_cast<std::int64_t>(std::llround(static_cast<double>(graph.count()) / speed_)));
}

}  // namespace ptg::runtime
