// Error of estimated poses (marker.fusion's robot pose, camera registrations) against the truth:
// position error in metres and orientation error as the angle of the relative rotation in
// degrees, per pair and summarised (count, mean, median, RMSE, max). Plain C++ and Eigen.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

namespace ptg::eval {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // metres
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // normalised before use
};

struct PosePair {
  Pose estimated;
  Pose truth;
};

// Of a set of non-negative errors; all NaN (count 0) for an empty set.
struct ErrorSummary {
  std::size_t count = 0;
  double mean = 0.0;
  double median = 0.0;  // the mean of the two middle values for an even count
  double rmse = 0.0;
  double max = 0.0;
};

struct PoseErrors {
  std::vector<double> position_errors_m;       // per pair, in the order given
  std::vector<double> orientation_errors_deg;  // per pair, in [0, 180]
  ErrorSummary position;                       // metres
  ErrorSummary orientation;                    // degrees
};

double position_error_m(const Pose& estimated, const Pose& truth);

// The angle of estimated^-1 * truth; q and -q are the same rotation (0 degrees apart). Throws
// std::invalid_argument for a quaternion of zero or non-finite norm.
double orientation_error_deg(const Eigen::Quaterniond& estimated, const Eigen::Quaterniond& truth);

ErrorSummary summarize_errors(std::span<const double> errors);

PoseErrors score_poses(std::span<const PosePair> pairs);

}  // namespace ptg::eval
