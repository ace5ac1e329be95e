#include "components/eval/core/detail.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace ptg::eval::detail {
namespace {

void require_unique(const std::vector<Object>& objects, const char* side, std::int64_t stamp_ns) {
  std::unordered_set<std::uint32_t> seen;
  for (const Object& o : objects) {
    if (seen.insert(o.id).second) continue;
    throw std::invalid_argument("pteval: " + std::string(side) + " id " + std::to_string(o.id) +
                                " appears twice in the frame at stamp " + std::to_string(stamp_ns) +
                                " ns");
  }
}

}  // namespace

double floor_distance(const Object& a, const Object& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

void require_valid_threshold(double threshold_m) {
  if (std::isfinite(threshold_m) && threshold_m > 0.0) return;
  throw std::invalid_argument("pteval: the match threshold must be finite and > 0 m, got " +
                              std::to_string(threshold_m));
}

void require_unique_ids(const Frame& frame) {
  require_unique(frame.truth, "truth", frame.stamp_ns);
  require_unique(frame.hypotheses, "hypothesis", frame.stamp_ns);
}

util::CostMatrix distance_matrix(const std::vector<Object>& truth,
                                 const std::vector<Object>& hypotheses) {
  util::CostMatrix costs(truth.size(), hypotheses.size(), 0.0);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    for (std::size_t h = 0; h < hypotheses.size(); ++h) {
      costs.at(t, h) = floor_distance(truth[t], hypotheses[h]);
    }
  }
  return costs;
}

}  // namespace ptg::eval::detail
