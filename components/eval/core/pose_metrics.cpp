#include "components/eval/core/pose_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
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

Pose interpolate(const Pose& a, const Pose& b, double w) {
  Pose out;
  out.position = a.position + w * (b.position - a.position);
  out.orientation = normalized(a.orientation).slerp(w, normalized(b.orientation));
  return out;
}

TruthAt truth_at(std::span<const StampedPose> truth, std::int64_t stamp_ns,
                 std::int64_t max_gap_ns) {
  TruthAt out;
  const auto after =
      std::lower_bound(truth.begin(), truth.end(), stamp_ns,
                       [](const StampedPose& s, std::int64_t stamp) { return s.stamp_ns < stamp; });
  if (after != truth.end() && after->stamp_ns == stamp_ns) {
    out.pose = after->pose;
    return out;
  }
  if (after == truth.begin() || after == truth.end()) {
    out.miss = TruthMiss::kOutsideSpan;
    return out;
  }
  const auto before = std::prev(after);
  out.gap_ns = std::min(stamp_ns - before->stamp_ns, after->stamp_ns - stamp_ns);
  if (out.gap_ns > max_gap_ns) {
    out.miss = TruthMiss::kGapTooLarge;
    return out;
  }
  const double w = static_cast<double>(stamp_ns - before->stamp_ns) /
                   static_cast<double>(after->stamp_ns - before->stamp_ns);
  out.pose = interpolate(before->pose, after->pose, w);
  return out;
}

Pose raised(const Pose& base, double height_m) {
  Pose out = base;
  out.position += normalized(base.orientation) * Eigen::Vector3d(0, 0, height_m);
  return out;
}

TagCoverage tag_coverage(std::span<const CameraTags> seen) {
  std::map<std::string, std::set<std::int32_t>> ids_of;
  for (const CameraTags& c : seen) {
    if (!c.ids.empty()) ids_of[c.camera].insert(c.ids.begin(), c.ids.end());
  }
  std::map<std::int32_t, std::size_t> cameras_of_id;
  for (const auto& [camera, ids] : ids_of) {
    for (const std::int32_t id : ids) ++cameras_of_id[id];
  }
  TagCoverage out;
  out.cameras = ids_of.size();
  for (const auto& [camera, ids] : ids_of) {
    const bool shares = std::any_of(ids.begin(), ids.end(),
                                    [&](std::int32_t id) { return cameras_of_id.at(id) >= 2; });
    if (shares) ++out.sharing;
  }
  out.view = out.sharing >= 2  ? TagView::kTwoCameras
             : out.cameras > 0 ? TagView::kOneCamera
                               : TagView::kNone;
  return out;
}

std::size_t distance_bin(double distance_m) {
  if (!(distance_m >= 0.0)) return kDistanceBins;
  const double bin = std::floor(distance_m / kDistanceBinWidthM);
  return bin >= static_cast<double>(kDistanceBins - 1) ? kDistanceBins - 1
                                                       : static_cast<std::size_t>(bin);
}

}  // namespace ptg::eval
