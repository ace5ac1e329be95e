// Where everyone is at scenario time t: paths turned into timed polylines once, then looked up.
// Pure functions of (scenario, t): two processes rendering the same instant agree exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "components/sim/core/scenario.hpp"

namespace ptg::sim {

struct TimedPoint {
  double t = 0;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double walked_m = 0;  // path length up to here, for the gait
  // With turns (Trajectory::Heading::kKeys) only: the heading here, unwrapped so that it is
  // linear in t between keys, and the angle turned on the spot up to here.
  double heading_rad = 0;
  double turned_rad = 0;
};

// A polyline walked at constant speed with pauses; position, velocity and distance at any t.
class Trajectory {
 public:
  // kMotion: the heading is the direction of the latest motion (it jumps at corners), as people
  // walk. kKeys: the keys' headings, interpolated in time (the robot turning at a finite rate).
  enum class Heading { kMotion, kKeys };
  Trajectory() = default;
  explicit Trajectory(std::vector<TimedPoint> keys, bool periodic = false,
                      Heading heading = Heading::kMotion);
  // Builds the polyline of a path; random walks are drawn from `seed`. With a turn rate the
  // path stops at each corner and turns on the spot, which delays everything after the turn.
  static Trajectory from_path(const PathSpec& path, double start_s, double duration_s,
                              std::uint64_t seed);

  struct Sample {
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
    double heading_rad = 0;  // kMotion: direction of the last motion (kept while standing)
    double walked_m = 0;
    double yaw_rate_rad_s = 0;  // kKeys only: turning on the spot (0 with kMotion's jumps)
    double turned_rad = 0;      // kKeys only: angle turned on the spot so far, laps included
  };
  Sample at(double t) const;
  const std::vector<TimedPoint>& keys() const { return keys_; }

 private:
  std::vector<TimedPoint> keys_;
  bool periodic_ = false;
  Heading heading_ = Heading::kMotion;
};

struct PersonState {
  std::uint32_t id = 0;
  bool present = false;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double yaw_rad = 0;
  double height_m = 1.75;
  double gait_phase_rad = 0;  // 0..2 pi over one stride
  double speed_mps = 0;
};

struct RobotState {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();    // world_T_base, base on the floor
  Eigen::Isometry3d marker = Eigen::Isometry3d::Identity();  // world_T_cube centre
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double walked_m = 0;
  // About z, + counter-clockwise: the turn rate while turning on the spot (spin, or a path with
  // turn_rate_rad_s), else 0 (a heading that jumps at corners has no rate).
  double yaw_rate_rad_s = 0;
  double turned_rad = 0;  // angle turned on the spot since t = 0 (odometry's turning drift)
};

// The body as capsules (spheres are capsules with a == b): legs, torso, arms, head. Articulated
// enough that silhouettes change with the gait, as the detectors and the ToF propagator see.
struct BodyPart {
  Capsule shape;
  enum class Kind { kLeg, kTorso, kArm, kHead } kind = Kind::kTorso;
};
std::vector<BodyPart> body_parts(const PersonState& p);

class Motion {
 public:
  explicit Motion(Scenario scenario);
  std::vector<PersonState> people(double t) const;
  std::optional<RobotState> robot(double t) const;
  // The robot's wheel odometry at t: the true pose with an error that grows with the distance
  // travelled, as a random walk drawn from the scenario seed.
  std::optional<Eigen::Isometry3d> odometry(double t) const;
  // world_T_camera at t: the fixed pose, or for a camera on the robot world_T_base(t) *
  // base_T_camera (the t = 0 pose when the scenario has no robot, which files refuse).
  Eigen::Isometry3d camera_pose(const Camera& camera, double t) const;
  const Scenario& scenario() const { return scenario_; }

 private:
  Scenario scenario_;
  std::vector<Trajectory> paths_;  // one per person (beside: the other's, shifted)
  std::optional<Trajectory> robot_path_;
};

}  // namespace ptg::sim
