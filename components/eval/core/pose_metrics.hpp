// Error of estimated poses (marker.fusion's robot pose, camera registrations) against the truth:
// position error in metres and orientation error as the angle of the relative rotation in
// degrees, per pair and summarised (count, mean, median, RMSE, max); the truth at an estimate's
// own stamp, how many cameras saw the marker then, and distance bins. Plain C++ and Eigen.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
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

// ---- the truth at an estimate's stamp ----

struct StampedPose {
  std::int64_t stamp_ns = 0;
  Pose pose;
};

// Linear in position, slerp (the shorter way) in orientation; w = 0 gives a, 1 gives b.
Pose interpolate(const Pose& a, const Pose& b, double w);

// Why an estimate has no truth: its stamp is before the first or after the last truth sample,
// or the nearer of the two samples around it is farther than the largest gap allowed.
enum class TruthMiss { kNone, kOutsideSpan, kGapTooLarge };

struct TruthAt {
  std::optional<Pose> pose;  // set when miss is kNone
  TruthMiss miss = TruthMiss::kNone;
  std::int64_t gap_ns = 0;  // to the nearer truth sample (0 on one); 0 when outside the span
};

// The truth interpolated at stamp_ns between the two samples around it (a sample at that very
// stamp is taken as it is). `truth` sorted by stamp; of equal stamps the first is used.
// Interpolating rather than taking the nearest sample matters for a turning robot: at 30 Hz and
// 0.5 rad/s the nearest sample is up to 0.48 degrees off in heading by itself.
TruthAt truth_at(std::span<const StampedPose> truth, std::int64_t stamp_ns,
                 std::int64_t max_gap_ns);

// The pose moved height_m along its own z axis: base * translation(0, 0, h), which is where the
// simulator puts the marker cube's centre above the robot base.
Pose raised(const Pose& base, double height_m);

// ---- which cameras saw the marker ----

// The tag ids one camera detected in its image of a given stamp.
struct CameraTags {
  std::string camera;
  std::vector<std::int32_t> ids;
};

enum class TagView {
  kNone,        // no camera saw a tag: the estimate was predicted (or from odometry)
  kOneCamera,   // tags seen, but no tag id by two cameras (one camera, or each its own face)
  kTwoCameras,  // some tag id (a face of the cube) detected by two or more cameras
};

struct TagCoverage {
  std::size_t cameras = 0;  // cameras that detected at least one tag
  std::size_t sharing = 0;  // cameras that detected a tag id another camera detected too
  TagView view = TagView::kNone;
};

// A camera named twice counts once (its ids merged).
TagCoverage tag_coverage(std::span<const CameraTags> seen);

// ---- distance bins ----

// [0, 1), [1, 2), [2, 3), [3, 4), [4, 5), [5, inf) metres.
inline constexpr std::size_t kDistanceBins = 6;
inline constexpr double kDistanceBinWidthM = 1.0;
// The bin of a distance; a negative or NaN distance has none (kDistanceBins).
std::size_t distance_bin(double distance_m);

}  // namespace ptg::eval
