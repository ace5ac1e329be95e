// Internal helpers shared by the pteval metric files (not part of the public API): ratios that
// are NaN when undefined, floor distances, and the input checks every tracking metric makes.
// Included only by components/eval/core/*.cpp.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "components/eval/core/tracking_metrics.hpp"
#include "components/util/core/assignment.hpp"

namespace ptg::eval::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// num / den, or NaN where den is 0: an undefined score stays visibly undefined (JSON null).
inline double ratio(double num, double den) {
  return den == 0.0 ? kNaN : num / den;
}
inline double ratio(std::uint64_t num, std::uint64_t den) {
  return ratio(static_cast<double>(num), static_cast<double>(den));
}

double floor_distance(const Object& a, const Object& b);

// Throws std::invalid_argument unless threshold_m is finite and > 0.
void require_valid_threshold(double threshold_m);

// Throws std::invalid_argument if an id appears twice among the truth or the hypotheses of a
// frame: per-id bookkeeping (ID switches, identities) would be meaningless.
void require_unique_ids(const Frame& frame);

// truth.size() x hypotheses.size() floor distances, for util::hungarian.
util::CostMatrix distance_matrix(const std::vector<Object>& truth,
                                 const std::vector<Object>& hypotheses);

}  // namespace ptg::eval::detail
