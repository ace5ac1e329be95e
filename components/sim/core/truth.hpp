// Ground truth made from a scenario: each person's surface as a point cloud (what the ToF
// propagator's delayed ground truth stands for), and truth turned into imperfect detections
// (what a detector would send), to test the tracker alone.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "components/sim/core/motion.hpp"
#include "components/sim/core/scenario.hpp"

namespace ptg::sim {

// Points on the body's surface, one per voxel of `voxel_m`, in the world frame; at most
// `max_points` (a 5 cm voxel gives about 900-1000 for an adult; a message holds 8192).
std::vector<Eigen::Vector3f> body_surface(const PersonState& person, double voxel_m,
                                          std::size_t max_points);

struct DetectionNoise {
  double position_sigma_m = 0.05;  // on x and y, each
  double height_sigma_m = 0.03;
  double miss_rate = 0.05;       // probability that a present person is not detected
  double false_positives = 0.1;  // mean false detections per frame (Poisson)
  // False detections are drawn uniformly in this floor region (x_min, y_min, x_max, y_max).
  std::array<double, 4> region{0, 0, 8, 6};
};

struct SimulatedDetection {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // at half height
  double height_m = 0;
  double confidence = 0;
  std::uint32_t truth_id = 0;  // 0: a false positive
};

// Whether `camera` sees a world point: in front of it, inside its depth image (its colour
// image for a colour-only camera) and within its range. No occlusion.
bool camera_sees(const Camera& camera, const Eigen::Vector3d& world);
// The same from another pose of the camera (world_T_camera): a camera on the robot, at the
// instant the robot stood where it does in the truth.
bool camera_sees(const Camera& camera, const Eigen::Isometry3d& world_T_camera,
                 const Eigen::Vector3d& world);

// Deterministic from `seed` and `frame`.
std::vector<SimulatedDetection> simulate_detections(const std::vector<PersonState>& people,
                                                    const DetectionNoise& noise, std::uint64_t seed,
                                                    std::uint64_t frame);

}  // namespace ptg::sim
