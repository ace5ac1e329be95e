#include "components/eval/core/pose_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "components/eval/core/detail.hpp"

namespace ptg::eval {
namespace {

Eigen::Quaterniond normalized(const Eigen::Quaterniond& q) {
  const double norm = q.norm();
  if (std::isfinite(norm) && norm > 0.0) return q.normalized();
  throw std::invalid_argument("pteval: a pose orientation quaternion has zero or non-finite norm");
}

double median_of(std::vector<double> values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

double position_error_m(const Pose& estimated, const Pose& truth) {
  return (estimated.position - truth.position).norm();
}

double orientation_error_deg(const Eigen::Quaterniond& estimated, const Eigen::Quaterniond& truth) {
  const Eigen::Quaterniond relative = normalized(estimated).conjugate() * normalized(truth);
  // atan2 of the half-angle's sine and cosine stays accurate near 0 and 180 degrees, where acos
  // of w does not; |w| folds q and -q together.
  const double half_angle = std::atan2(relative.vec().norm(), std::abs(relative.w()));
  return 2.0 * half_angle * 180.0 / std::numbers::pi;
}

ErrorSummary summarize_errors(std::span<const double> errors) {
  ErrorSummary s;
  s.count = errors.size();
  if (errors.empty()) {
    s.mean = s.median = s.rmse = s.max = detail::kNaN;
    return s;
  }
  double sum = 0.0;
  double square_sum = 0.0;
  for (const double e : errors) {
    sum += e;
    square_sum += e * e;
  }
  const auto n = static_cast<double>(errors.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(square_sum / n);
  s.max = *std::max_element(errors.begin(), errors.end());
  s.median = median_of({errors.begin(), errors.end()});
  return s;
}

PoseErrors score_poses(std::span<const PosePair> pairs) {
  PoseErrors result;
  for (const PosePair& p : pairs) {
    result.position_errors_m.push_back(position_error_m(p.estimated, p.truth));
    result.orientation_errors_deg.push_back(
        orientation_error_deg(p.estimated.orientation, p.truth.orientation));
  }
  result.position = summarize_errors(result.position_errors_m);
  result.orientation = summarize_errors(result.orientation_errors_deg);
  return result;
}

}  // namespace ptg::eval
