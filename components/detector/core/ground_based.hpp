// The ground-based people detector (seed 004 section 2.1; OpenPTrack, and PCL's
// GroundBasedPeopleDetectionApp as the reference to match and beat) on one organized cloud:
// points near the ground plane removed, the rest voxelised, voxels clustered, clusters split at
// heads (a person beside a person), kept by height and size, optionally scored by a HOG + SVM
// classifier on the colour window.
//
// Everything is computed in the ground's frame (up = the plane's normal, one horizontal axis
// along the camera's x), not in the camera's: heights are distances to the plane and the head
// search runs across the view on the floor. This is seed 004's rotation of the cloud for strongly
// tilted cameras (section 2.1.5), done per point inside the one pass that voxelises the cloud
// instead of as a transform of the whole cloud first. PCL's app measures a cluster's height at
// its lowest camera y, which only holds for a camera that is not tilted.
//
// Speed (goal: 3x PCL's app with the same detections): one pass over the cloud
// fuses ground removal, the ground refit sums and voxelisation into an open-addressing hash of
// voxel keys with a cache of the previous pixel's voxel (neighbouring pixels mostly share one);
// clustering joins each voxel with its 26 neighbours in that hash by union-find instead of a
// k-d tree radius search. No allocation per frame once the buffers have grown.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "components/detector/core/person_detection.hpp"

namespace ptg::detection {

struct GroundBasedConfig {
  double voxel_m = 0.06;      // voxel grid size (seed 004, PCL's default)
  int sampling_factor = 1;    // use every n-th row and column of the organized cloud
  double min_height_m = 1.0;  // a person's height above the ground, limits
  double max_height_m = 2.3;
  // As in PCL's app, the width limits bound a cluster's voxel count: min_height * min_width /
  // voxel^2 .. max_height * max_width / voxel^2.
  double min_width_m = 0.1;
  double max_width_m = 8.0;
  double heads_min_distance_m = 0.3;  // two heads closer than this on the floor are one
  double merge_distance_m = 0.4;      // clusters whose centres are closer on the floor merge
  double ground_band_m = 0.0;         // points lower than this are ground; 0: 2 x voxel_m
  // Along the optical axis (PCL's fov limits, 0..50 m there). A Kinect v1's depth beyond about
  // 6.5 m is too coarse to cluster (its disparity step is some 15 cm there): far walls break
  // into person-sized pieces.
  double min_range_m = 0.0;
  double max_range_m = 6.5;
  // Refit the plane to this frame's ground points by least squares before measuring heights (as
  // PCL's app does) when at least this many fall in the band; 0 disables the refit.
  std::size_t refit_min_points = 0;  // 0: PCL's rule, 300 * 0.06 / voxel / sampling^2 voxels
  bool refit_ground = true;
  bool head_centroid = true;  // place a person at its head's floor projection (PCL default)
  // A cluster whose top projects within this many pixels (at full resolution) of the image's
  // top edge is cut by the field of view: its height is unknown and it is dropped. This is what
  // keeps a wall seen up to the edge of the view, split at its "heads", from being people when
  // no HOG stage runs. 0 disables it.
  double top_margin_px = 8.0;
  double min_confidence = -1.5;  // with a classifier: clusters at or below are dropped

  std::vector<std::string> problems() const;
};

// An organized cloud in the camera's optical frame, as the messages carry it: one array per
// coordinate (NaN where there is no depth) and optionally 3 bytes of colour per point.
struct CloudView {
  int width = 0;
  int height = 0;
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  const std::uint8_t* rgb = nullptr;  // r, g, b per point, or nullptr
  std::size_t size() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
};

// Pinhole intrinsics of the cloud's pixel grid (full resolution).
struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  bool valid() const { return fx > 0 && fy > 0; }
};

// The image window a person occupies, for a classifier: its height in pixels (bottom to top on
// the floor's vertical) and the centre's pixel, as PCL's PersonClassifier::evaluate takes them.
struct PersonWindow {
  double height_px = 0;
  double centre_u = 0;
  double centre_v = 0;
};
// A confidence for a window of the frame's colour image (higher: more likely a person).
using WindowClassifier = std::function<double(const PersonWindow&)>;

// Intrinsics of an organized cloud from its own points (u = fx x / z + cx, v = fy y / z + cy,
// fitted by least squares over valid pixels), for clouds that come without a CameraInfo. Invalid
// (fx = 0) when fewer than 100 pixels are valid or the fit is degenerate.
Intrinsics intrinsics_from_cloud(const CloudView& cloud);

struct GroundBasedStats {
  std::uint64_t frames = 0;
  std::uint64_t bad_frames = 0;           // null arrays, zero size: refused
  std::uint64_t non_finite_points = 0;    // NaN or infinite coordinates skipped
  std::uint64_t ground_points = 0;        // removed as ground (last frame)
  std::uint64_t voxels = 0;               // occupied above the ground (last frame)
  std::uint64_t clusters = 0;             // before the person limits (last frame)
  std::uint64_t rejected_size = 0;        // clusters with too few or too many voxels, all frames
  std::uint64_t rejected_height = 0;      // outside the height limits, all frames
  std::uint64_t rejected_confidence = 0;  // at or below min_confidence, all frames
  std::uint64_t rejected_cut = 0;         // top cut by the image's top edge, all frames
  std::uint64_t excluded_points = 0;      // inside an excluded box (last frame)
  std::uint64_t ground_refits = 0;
  std::uint64_t ground_refits_refused = 0;  // the refit moved the plane implausibly far
};

class GroundBasedDetector {
 public:
  // Throws std::invalid_argument listing config.problems(), or for a plane whose normal is not
  // a unit vector.
  GroundBasedDetector(const GroundBasedConfig& config, const GroundPlane& ground_in_camera);

  // People in the camera frame. Without a classifier confidence is 1 for every person kept.
  // Without valid intrinsics they are fitted from the cloud's own points (once per cloud size);
  // a cloud they cannot be fitted from skips the classifier and the top-edge check. A bad frame
  // is counted and returns nothing.
  std::vector<PersonDetection> detect(const CloudView& cloud, const Intrinsics& intrinsics = {},
                                      const WindowClassifier& classifier = {});

  // Regions whose points are never people (equipment, a robot arm bolted to the table), as
  // axis-aligned boxes in a frame `frame_T_camera` maps the cloud into (the world). Replaces the
  // previous ones; an empty list removes them.
  void set_exclusions(const Eigen::Isometry3d& frame_T_camera,
                      const std::vector<Eigen::AlignedBox3d>& boxes);

  const GroundPlane& configured_ground() const { return ground_; }
  // The plane the last frame measured heights from (refitted, or the configured one).
  const GroundPlane& frame_ground() const { return frame_ground_; }
  const GroundBasedStats& stats() const { return stats_; }
  const GroundBasedConfig& config() const { return config_; }

 private:
  struct Voxel {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();  // camera frame
    std::uint32_t count = 0;
    std::int32_t ix = 0, iy = 0, iz = 0;  // voxel coordinates in the ground frame
  };
  struct Cluster;

  void voxelise(const CloudView& cloud);
  void refit_ground();
  void cluster_voxels();
  std::vector<Cluster> person_clusters();
  std::uint32_t find(std::uint32_t v);
  const Intrinsics& intrinsics_for(const CloudView& cloud, const Intrinsics& given);

  GroundBasedConfig config_;
  GroundPlane ground_;
  GroundPlane frame_ground_;
  Eigen::Vector3d axis_x_, axis_y_;  // the ground frame's horizontal axes, in the camera frame
  GroundBasedStats stats_;
  Eigen::Isometry3f exclusion_T_camera_ = Eigen::Isometry3f::Identity();
  std::vector<Eigen::AlignedBox3f> exclusions_;
  Intrinsics fitted_;  // from the cloud, for fitted_size_ points
  std::size_t fitted_size_ = 0;

  // Open addressing: keys_[slot] = packed voxel key or kEmpty, slot_voxel_[slot] = index in
  // voxels_. used_slots_ lists what to clear for the next frame.
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> slot_voxel_;
  std::vector<std::uint32_t> used_slots_;
  std::vector<Voxel> voxels_;
  std::vector<Eigen::Vector3f> centroids_;  // per voxel, camera frame
  std::vector<std::uint32_t> parent_;       // union-find over voxels
  // Ground band sums for the refit (camera frame, double: thousands of points).
  Eigen::Vector3d ground_sum_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ground_outer_ = Eigen::Matrix3d::Zero();
  std::size_t ground_count_ = 0;
};

}  // namespace ptg::detection
