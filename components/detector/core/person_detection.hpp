// What every people detector's core returns, and the ground plane they measure heights from.
// Plain C++: the adapters turn PersonDetection into msg::Detection in the world frame.
#pragma once

#include <Eigen/Core>

namespace ptg::detection {

// A plane n . p + d = 0 with a unit normal n pointing up, out of the floor: signed_height(p) is
// a point's height above the floor in metres (negative below it). In the camera's frame for the
// cores; the adapters derive it from the camera's pose (world z = 0) or take it from the
// calibration file.
struct GroundPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0.0;

  double signed_height(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
  Eigen::Vector3d project(const Eigen::Vector3d& p) const { return p - signed_height(p) * normal; }
};

// One person in the frame of the input (the camera's, for the cores).
struct PersonDetection {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d bottom = Eigen::Vector3d::Zero();    // m, on the floor below the person
  Eigen::Vector3d top = Eigen::Vector3d::Zero();       // m, the highest point
  double height_m = 0.0;                               // top above the floor
  double width_m = 0.0;                                // extent across the view
  double confidence = 0.0;                             // detector specific, higher is surer
  double distance_m = 0.0;                             // centroid from the camera centre
};

}  // namespace ptg::detection
