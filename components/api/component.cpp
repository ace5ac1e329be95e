#include "components/api/component.hpp"

#include <cmath>
#include <string>

namespace ptg::component {

std::chrono::nanoseconds period_of(double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("rate " + std::to_string(rate_hz) +
                                " Hz: expected a positive rate");
  }
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(1e9 / rate_hz)));
}

}  // namespace ptg::component
