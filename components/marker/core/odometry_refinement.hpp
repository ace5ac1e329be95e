// Odometry refinement (seed 004 section 3 and figure 29): wheel odometry carries the
// robot's pose between marker fixes and is re-anchored at each fix that agrees with it, so its
// drift is bounded by what accumulates between two consistent fixes.
//
// world_T_base(t) = world_T_odom * odom_T_base(t), with world_T_odom set at a fix at stamp t_f to
// world_T_base_fix(t_f) * odom_T_base(t_f)^-1 (odometry interpolated at t_f). Plain C++ and
// Eigen; not thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace ptg::marker {

struct OdometryRefinementConfig {
  // A fix further than this from where the anchored odometry puts the robot is inconsistent
  // (a bad fix, or odometry that slipped): it does not move the anchor.
  double gate_m = 0.15;
  double gate_deg = 5;
  // Inconsistent fixes for this long: the fixes are right, the anchor is set again (counted).
  double reanchor_after_s = 1.0;
  double history_s = 5;     // odometry kept for interpolation at a (late) fix's stamp
  double max_hold_s = 0.1;  // a stamp past the newest odometry by at most this holds it
  std::vector<std::string> problems() const;
};

struct OdometryRefinementStats {
  std::uint64_t odometry = 0;
  std::uint64_t malformed = 0;  // non-finite or non-rigid odometry or fixes
  std::uint64_t fixes = 0;
  std::uint64_t anchored = 0;      // consistent fixes (the first one included)
  std::uint64_t inconsistent = 0;  // fixes outside the gate
  std::uint64_t reanchored = 0;    // after reanchor_after_s of inconsistent fixes
  std::uint64_t no_odometry = 0;   // fixes at a stamp the odometry history does not cover
  double max_correction_m = 0;     // largest jump of an accepted re-anchoring: the drift bound
  double max_correction_deg = 0;
};

class OdometryRefinement {
 public:
  enum class Fix { kAnchored, kInconsistent, kReanchored, kNoOdometry, kMalformed };

  explicit OdometryRefinement(OdometryRefinementConfig config = {});  // throws on problems()

  // odom_T_base at its stamp; samples may come out of order.
  void add_odometry(std::int64_t stamp_ns, const Eigen::Isometry3d& odom_T_base);
  Fix add_fix(std::int64_t stamp_ns, const Eigen::Isometry3d& world_T_base);
  // The anchored odometry at `stamp_ns`; nullopt before the first anchor or outside the history.
  std::optional<Eigen::Isometry3d> world_T_base(std::int64_t stamp_ns) const;
  std::optional<Eigen::Isometry3d> odometry_at(std::int64_t stamp_ns) const;
  std::optional<std::int64_t> newest_odometry_ns() const;
  bool anchored() const { return anchor_.has_value(); }
  const OdometryRefinementStats& stats() const { return stats_; }

 private:
  struct Sample {
    std::int64_t stamp_ns;
    Eigen::Quaterniond rotation;
    Eigen::Vector3d translation;
  };
  OdometryRefinementConfig config_;
  std::deque<Sample> history_;               // sorted by stamp
  std::optional<Eigen::Isometry3d> anchor_;  // world_T_odom
  std::int64_t inconsistent_since_ns_ = -1;
  OdometryRefinementStats stats_;
};

}  // namespace ptg::marker
