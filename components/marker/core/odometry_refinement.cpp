#include "components/marker/core/odometry_refinement.hpp"

#include "components/marker/core/cube_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ptg::marker {
namespace {

constexpr double kNsPerS = 1e9;

std::int64_t ns_of(double s) {
  return static_cast<std::int64_t>(std::llround(s * kNsPerS));
}

}  // namespace

std::vector<std::string> OdometryRefinementConfig::problems() const {
  std::vector<std::string> out;
  const auto positive = [&](double v, const std::string& name) {
    if (!(std::isfinite(v) && v > 0)) out.push_back(name + ": expected a positive number");
  };
  positive(gate_m, "odometry_gate_m");
  positive(gate_deg, "odometry_gate_deg");
  positive(reanchor_after_s, "reanchor_after_s");
  positive(history_s, "odometry history");
  if (!(std::isfinite(max_hold_s) && max_hold_s >= 0)) {
    out.emplace_back("odometry hold: expected a number >= 0");
  }
  return out;
}

OdometryRefinement::OdometryRefinement(OdometryRefinementConfig config) : config_(config) {
  if (const auto p = config_.problems(); !p.empty()) {
    throw std::invalid_argument("odometry refinement: " + p.front());
  }
}

void OdometryRefinement::add_odometry(std::int64_t stamp_ns, const Eigen::Isometry3d& odom_T_base) {
  if (!is_rigid(odom_T_base)) {
    ++stats_.malformed;
    return;
  }
  ++stats_.odometry;
  Sample s{stamp_ns, Eigen::Quaterniond(odom_T_base.linear()).normalized(),
           odom_T_base.translation()};
  const auto at = std::upper_bound(history_.begin(), history_.end(), stamp_ns,
                                   [](std::int64_t t, const Sample& x) { return t < x.stamp_ns; });
  if (at != history_.begin() && std::prev(at)->stamp_ns == stamp_ns) {
    *std::prev(at) = s;  // a repeat of one stamp replaces it
  } else {
    history_.insert(at, s);
  }
  const std::int64_t keep_from = history_.back().stamp_ns - ns_of(config_.history_s);
  while (history_.size() > 2 && history_.front().stamp_ns < keep_from) history_.pop_front();
}

std::optional<Eigen::Isometry3d> OdometryRefinement::odometry_at(std::int64_t stamp_ns) const {
  if (history_.empty() || stamp_ns < history_.front().stamp_ns) return std::nullopt;
  const auto to_pose = [](const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = q.toRotationMatrix();
    p.translation() = t;
    return p;
  };
  if (stamp_ns >= history_.back().stamp_ns) {
    if (stamp_ns - history_.back().stamp_ns > ns_of(config_.max_hold_s)) return std::nullopt;
    return to_pose(history_.back().rotation, history_.back().translation);
  }
  const auto after =
      std::upper_bound(history_.begin(), history_.end(), stamp_ns,
                       [](std::int64_t t, const Sample& x) { return t < x.stamp_ns; });
  const auto& b = *after;
  const auto& a = *std::prev(after);
  const double w = static_cast<double>(stamp_ns - a.stamp_ns) /
                   static_cast<double>(std::max<std::int64_t>(1, b.stamp_ns - a.stamp_ns));
  return to_pose(a.rotation.slerp(w, b.rotation),
                 a.translation + w * (b.translation - a.translation));
}

OdometryRefinement::Fix OdometryRefinement::add_fix(std::int64_t stamp_ns,
                                                    const Eigen::Isometry3d& world_T_base) {
  if (!is_rigid(world_T_base)) {
    ++stats_.malformed;
    return Fix::kMalformed;
  }
  ++stats_.fixes;
  const auto odom = odometry_at(stamp_ns);
  if (!odom) {
    ++stats_.no_odometry;
    return Fix::kNoOdometry;
  }
  const Eigen::Isometry3d anchor = world_T_base * odom->inverse();
  if (!anchor_) {
    anchor_ = anchor;
    ++stats_.anchored;
    return Fix::kAnchored;
  }
  const Eigen::Isometry3d predicted = *anchor_ * *odom;
  const double dp = (predicted.translation() - world_T_base.translation()).norm();
  const double da =
      Eigen::AngleAxisd(predicted.linear().transpose() * world_T_base.linear()).angle() * 180 /
      std::numbers::pi;
  Fix outcome = Fix::kAnchored;
  if (dp > config_.gate_m || da > config_.gate_deg) {
    if (inconsistent_since_ns_ < 0) inconsistent_since_ns_ = stamp_ns;
    if (static_cast<double>(stamp_ns - inconsistent_since_ns_) / kNsPerS <
        config_.reanchor_after_s) {
      ++stats_.inconsistent;
      return Fix::kInconsistent;
    }
    ++stats_.reanchored;
    outcome = Fix::kReanchored;
  } else {
    ++stats_.anchored;
    stats_.max_correction_m = std::max(stats_.max_correction_m, dp);
    stats_.max_correction_deg = std::max(stats_.max_correction_deg, da);
  }
  inconsistent_since_ns_ = -1;
  anchor_ = anchor;
  return outcome;
}

std::optional<Eigen::Isometry3d> OdometryRefinement::world_T_base(std::int64_t stamp_ns) const {
  if (!anchor_) return std::nullopt;
  const auto odom = odometry_at(stamp_ns);
  if (!odom) return std::nullopt;
  return *anchor_ * *odom;
}

std::optional<std::int64_t> OdometryRefinement::newest_odometry_ns() const {
  if (history_.empty()) return std::nullopt;
  return history_.back().stamp_ns;
}

}  // namespace ptg::marker
