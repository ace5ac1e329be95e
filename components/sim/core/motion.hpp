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
};

// A polyline walked at constant speed with pauses; position, velocity and distance at any t.
class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<TimedPoint> keys, bool periodic = false);
  // Builds the polyline of a path; random walks are drawn from `seed`.
  static Trajectory from_path(const PathSpec& path, double start_s, double duration_s,
                              std::uint64_t seed);

  struct Sample {
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
    double heading_rad = 0;  // direction of the last motion (kept while standing)
    double walked_m = 0;
  };
  Sample at(double t) const;
  const std::vector<TimedPoint>& keys() const { return keys_; }

 private:
  std::vector<TimedPoint> keys_;
  bool periodic_ = false;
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
  const Scenario& scenario() const { return scenario_; }

 private:
  Scenario scenario_;
  std::vector<Trajectory> paths_;  // one per person (beside: the other's, shifted)
  std::optional<Trajectory> robot_path_;
};

}  // namespace ptg::sim
