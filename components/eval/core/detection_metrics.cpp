#include "components/eval/core/detection_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "components/util/core/assignment.hpp"

namespace ptg::eval {

DetectionScores score_detections(std::span<const Frame> frames, double threshold_m) {
  if (!std::isfinite(threshold_m) || threshold_m <= 0) {
    throw std::invalid_argument("detection threshold must be finite and > 0 m");
  }
  DetectionScores s;
  s.threshold_m = threshold_m;
  double sum = 0, sum_squares = 0;
  for (const Frame& f : frames) {
    ++s.frames;
    util::CostMatrix d(f.truth.size(), f.hypotheses.size(), 0.0);
    for (std::size_t r = 0; r < f.truth.size(); ++r) {
      for (std::size_t c = 0; c < f.hypotheses.size(); ++c) {
        d.at(r, c) = std::hypot(f.truth[r].x - f.hypotheses[c].x, f.truth[r].y - f.hypotheses[c].y);
      }
    }
    std::size_t matched = 0;
    const auto pairs = util::hungarian(d, threshold_m);
    for (std::size_t r = 0; r < pairs.size(); ++r) {
      if (pairs[r] == util::kUnassigned) continue;
      ++matched;
      const double e = d.at(r, static_cast<std::size_t>(pairs[r]));
      sum += e;
      sum_squares += e * e;
    }
    s.tp += matched;
    s.fn += f.truth.size() - matched;
    s.fp += f.hypotheses.size() - matched;
  }
  const auto ratio = [](std::size_t num, std::size_t den) {
    return den == 0 ? std::numeric_limits<double>::quiet_NaN()
                    : static_cast<double>(num) / static_cast<double>(den);
  };
  s.precision = ratio(s.tp, s.tp + s.fp);
  s.recall = ratio(s.tp, s.tp + s.fn);
  s.mean_error_m =
      s.tp == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(s.tp);
  s.rmse_m = s.tp == 0 ? std::numeric_limits<double>::quiet_NaN()
                       : std::sqrt(sum_squares / static_cast<double>(s.tp));
  return s;
}

}  // namespace ptg::eval
