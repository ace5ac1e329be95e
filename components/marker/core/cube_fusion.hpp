// The core of marker.fusion (seed 004 sections 2.3-2.4): the robot's cube located from
// the tags every camera sees, by two Kalman levels.
//
// Level 1, per tag: each camera's view of a tag, put in the world frame through that camera's
// pose, updates the tag's own filter (a random walk with a high process noise: it fuses the views
// of one instant across cameras and smooths little over time, seed 004 figure 18).
// Level 2, the cube: every tag updated since the last level-2 step gives a projected centre
// (the cube's pose through the tag's place on the cube); the centres that agree with each other
// and with the filter's prediction update a constant-velocity filter of the cube's pose. Rotation
// is a quaternion with a 3-vector error state (multiplicative EKF), never Euler angles.
//
// Covariances over (x, y, z, rx, ry, rz): metres, and radians of a rotation applied on the left
// in the world frame (R_true = exp([r]) R_estimated). Plain C++ and Eigen; not thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "components/marker/core/cube_model.hpp"

namespace ptg::marker {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct CubeFusionConfig {
  // Level 1: the tag's random walk, m/sqrt(s) and rad/sqrt(s).
  double tag_position_noise = 0.5;
  double tag_rotation_noise = 1.0;
  // Level 2: white acceleration and angular acceleration, m/s^2/sqrt(Hz) and rad/s^2/sqrt(Hz).
  double acceleration_noise = 0.5;
  double angular_acceleration_noise = 1.0;
  // Added to every view's covariance: what a tag's own reprojection covariance leaves out (the
  // camera's calibration, the tag's print and placement on the cube).
  double min_position_sigma_m = 0.002;
  double min_rotation_sigma_deg = 0.2;
  // Projected centres further apart than this disagree (seed 004: imperfectly glued tags).
  double max_disagreement_m = 0.05;
  double max_disagreement_deg = 10;
  // Mahalanobis gate on a view (level 1) or a centre (level 2) against the prediction: chi-square
  // of 6 degrees of freedom, 22.46 = 99.9 %.
  double gate_chi2 = 22.46;
  // What the robot can do: a centre that would have it move or turn faster since the last fix
  // (plus max_disagreement_m / _deg for the views' noise) is a pose jump, and the filter's
  // velocities never exceed these.
  double max_speed_mps = 2.0;
  double max_turn_rate_deg_s = 180;
  double max_lag_s = 0.2;          // a view older than its filter by more is dropped (late)
  double reacquire_after_s = 1.0;  // only rejections for this long: start again from the views
  double tag_timeout_s = 0.5;      // a tag unseen this long starts afresh at its next view
  double lost_after_s = 2.0;       // no fix for this long: the cube is lost, the next fix restarts
  std::vector<std::string> problems() const;
};

// One tag seen by one camera, already in the world frame.
struct TagView {
  int id = 0;
  std::string camera;
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d world_T_tag = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();
};

// The cube's pose at stamp_ns, with its covariance.
struct CubeEstimate {
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d world_T_cube = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s, world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, world
  int tags = 0;                                                // centres that updated this estimate
  int cameras = 0;         // cameras whose views reached those tags since the last step
  bool restarted = false;  // this fix (re)initialised the filter
};

enum class ViewOutcome { kFused, kUnknownTag, kMalformed, kLate, kInconsistent, kRestarted };

struct CubeFusionStats {
  std::uint64_t views = 0;
  std::uint64_t fused_views = 0;
  std::uint64_t unknown_tags = 0;       // ids not on the cube
  std::uint64_t malformed = 0;          // non-finite pose or covariance, not positive definite
  std::uint64_t late_views = 0;         // older than max_lag_s behind their tag's filter
  std::uint64_t rejected_views = 0;     // outside a tag's gate (e.g. a pose flipped by IPPE)
  std::uint64_t steps = 0;              // level-2 steps that found new tags
  std::uint64_t fixes = 0;              // level-2 steps that updated the cube
  std::uint64_t inconsistent_tags = 0;  // centres disagreeing with the other tags of a step
  std::uint64_t pose_jumps = 0;         // centres outside the cube filter's gate
  std::uint64_t restarts = 0;           // first fix, after losing the cube, or reacquisitions
};

class CubeFusion {
 public:
  // Throws std::invalid_argument naming every problem of the model or the config.
  CubeFusion(CubeModel model, CubeFusionConfig config);

  // Level 1. Views may come in any order across cameras; per tag, up to max_lag_s late.
  ViewOutcome add(const TagView& view);
  // Level 2 over the tags updated since the last call; nullopt when none, or when every centre
  // was rejected (counted).
  std::optional<CubeEstimate> step();
  // The cube's pose extrapolated to `stamp_ns` by the constant-velocity model (covariance grown
  // accordingly); nullopt before the first fix or once lost.
  std::optional<CubeEstimate> predict(std::int64_t stamp_ns) const;
  // The last fix, if the cube is not lost.
  std::optional<CubeEstimate> last() const;

  const CubeModel& model() const { return model_; }
  const CubeFusionConfig& config() const { return config_; }
  const CubeFusionStats& stats() const { return stats_; }

 private:
  struct TagFilter {
    std::int64_t stamp_ns = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Matrix6d covariance = Matrix6d::Identity();
    std::int64_t rejecting_since_ns = -1;  // first of the current run of rejected views
    bool fresh = false;                    // updated since the last level-2 step
    std::vector<std::string> cameras;      // whose views made it fresh
  };
  using Matrix12d = Eigen::Matrix<double, 12, 12>;
  struct CubeFilter {  // state (p, v, r, w): position, velocity, rotation error, angular velocity
    std::int64_t stamp_ns = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
    Matrix12d covariance = Matrix12d::Identity();
  };
  struct Centre {
    int id = 0;
    std::int64_t stamp_ns = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Matrix6d covariance = Matrix6d::Identity();
  };

  void predict_in_place(CubeFilter& f, double dt_s) const;
  // false: outside the gate (not applied).
  bool update(CubeFilter& f, const Centre& c, const Matrix6d& extra_noise, bool gated) const;
  void restart_from(const std::vector<Centre>& centres);
  std::vector<Centre> consistent_subset(std::vector<Centre> centres);
  bool plausible(const Centre& c) const;  // against the last fix and the robot's limits
  CubeEstimate estimate_of(const CubeFilter& f) const;

  CubeModel model_;
  CubeFusionConfig config_;
  std::map<int, TagFilter> tags_;
  std::optional<CubeFilter> cube_;
  std::int64_t last_fix_ns_ = 0;
  std::int64_t rejecting_since_ns_ = -1;
  CubeFusionStats stats_;
  int last_tags_ = 0;
  int last_cameras_ = 0;
};

// Rotation vector <-> rotation matrix (the so(3) exponential and its inverse).
Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& r);
Eigen::Vector3d log_rotation(const Eigen::Matrix3d& rotation);
// J with exp(r + d) ~ exp(J d) exp(r): turns a rotation vector's covariance (a tag detector's
// rvec) into one of a rotation applied on the left.
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& r);
// The covariance of a point rigidly `lever` (world axes) away from a pose with `covariance`: the
// pose's rotation error moves it (a tag's projected cube centre, the chassis under the cube).
Matrix6d covariance_through_lever(const Matrix6d& covariance, const Eigen::Vector3d& lever);
// A camera-frame tag pose and its (translation, rvec) covariance into the world frame (left
// perturbation, world axes).
Matrix6d world_covariance(const Eigen::Isometry3d& world_T_camera,
                          const Eigen::Isometry3d& camera_T_tag, const Matrix6d& camera_covariance);

}  // namespace ptg::marker
