// Per-user segmentation of one depth camera (seed 001 sections 2.6.1 - 2.6.4), the core of
// detector.users: background subtraction learnt from the frames themselves, connected
// components with depth continuity, erosion of each user's mask with a rectangular kernel of
// size 2, back-projection, statistical outlier removal (k = 50, alpha = 1.0), centroid and its
// projection on the floor. The seed uses OpenNI/NITE for the user masks; this replaces that step
// with plain C++ so that any depth camera will do. Plain C++ and Eigen: the adapter turns the
// result into HumanClouds / Detections in the world frame.
//
// Camera frame: x right, y down, z forward (the optical frame); DepthFrame::metres holds the depth
// along z (what a Kinect or a ToF driver's depth image gives), not the range along the ray.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "components/detector/core/depth_frame.hpp"
#include "components/detector/core/person_detection.hpp"
#include "components/util/core/kd_tree.hpp"
#include "components/util/core/organised_outlier_removal.hpp"

namespace ptg::detection {

struct UserConfig {
  // --- Background model: the farthest stable depth of each pixel -------------------------------
  // People may be in the room from the first frame, so "the first frames are empty" cannot be
  // assumed. What a pixel sees behind everyone is the farthest depth it sees *steadily*: a person
  // in front of the wall is nearer than the wall, so when they step away the depth jumps back and
  // stays there. Each pixel keeps a background depth that only moves back (farther) when a
  // farther depth has been seen `stable_frames` times in a row within the noise; a single flying
  // pixel or a noise spike never moves it. Revealed background is farther than the old estimate,
  // so a person who walks away leaves no ghost (a running-mean model would leave one until it
  // forgets). A Gaussian per pixel updated only off the foreground is the alternative; it
  // learns a person standing in the first frames as background and then keeps a ghost at that
  // place, which is worse for a safety chain than the opposite failure of this model (a person
  // standing still from the first frame stays background until they move).
  // Frames before the first users are reported (30 Hz: one second). Must be >= stable_frames so
  // that a static scene is known when reporting starts.
  int learning_frames = 30;
  // A farther depth seen this many frames in a row (within the noise) becomes the background.
  int stable_frames = 10;
  // A *nearer* depth seen this many frames in a row becomes the background (furniture moved in).
  // 0 = never: in an operating room people stand still for minutes, and absorbing them would hide
  // them from the safety chain; the price is that a cart parked in view is a user until the
  // background is relearnt (a new UserSegmenter).
  int absorb_frames = 0;
  // Weight of a new depth in the background's running mean where the pixel agrees with it.
  double background_rate = 0.05;
  // Depth noise grows with the square of the depth for triangulating sensors (Khoshelham and
  // Elberink 2012: sigma ~ 1.4 mm * z^2 for the Kinect). A depth agrees with the background
  // within tolerance(z) = noise_base_m + noise_k_per_m * z^2 (about 3 sigma plus quantisation), and
  // a pixel is foreground when it is nearer than background - tolerance(z).
  double noise_base_m = 0.04;    // m
  double noise_k_per_m = 0.005;  // 1/m
  double min_depth_m = 0.3;      // nearer depths are no measurement (sensor's minimum range)
  double max_depth_m = 10.0;     // farther depths are no measurement
  // Foreground pixels must also be this high above the floor, so that the floor (and the feet's
  // shadows on it) never become a user.
  double min_point_height_m = 0.2;

  // --- Components ------------------------------------------------------------------------------
  // 8-connected neighbours join when their depths differ by less than
  // join_base_m + join_k_per_m * z^2 (surfaces seen at a slant step more than the noise).
  double join_base_m = 0.06;   // m
  double join_k_per_m = 0.01;  // 1/m
  // Components with fewer pixels are dropped; scaled by the frame's area against 640 x 480.
  int min_pixels_vga = 400;
  // Seed 001 section 2.6.2: each user's mask is eroded with a rectangular kernel of this size
  // (2: a 2 x 2 block, anchored as OpenCV anchors even kernels, so a pixel survives when its
  // left, upper and upper-left neighbours are in the same user; outside the image counts as
  // inside, as with OpenCV's default border). 0 or 1: no erosion.
  int erosion_size = 2;
  // A user's highest point must be this high above the floor (people, not chairs) ...
  double min_user_height_m = 1.0;
  // ... and at most this many users per frame, the largest kept (OpenNI's limit in seed 001).
  int max_users = 16;

  // --- Per-user cloud --------------------------------------------------------------------------
  // Seed 001 section 2.6.4: statistical outlier removal with k = 50 neighbours, alpha = 1.0.
  // sor_k = 0 turns it off.
  int sor_k = 50;
  double sor_alpha = 1.0;
  // The cloud is thinned to about one point per voxel_m before the outlier removal, for speed (a
  // person at 3 m is about 10000 pixels, one point per 2 cm leaves about 1000) and so that near
  // parts do not dominate the centroid. 0 = no thinning (one point per eroded pixel).
  double voxel_m = 0.02;
  // How the cloud is thinned and where the outlier removal finds each point's k neighbours:
  //  kImageWindow: the eroded pixels sampled on the image grid every voxel_m x fx / z pixels (z
  //    the user's median depth), each sample's neighbours the k nearest in space among the samples
  //    in a window of sor_window samples around it (geometry::organised_outlier_removal). About 5
  //    times faster than the k-d tree; it decides like PCL's StatisticalOutlierRemoval on the same
  //    samples for all but a fraction of a percent of them (tools/bench/users_bench.cpp).
  //  kVoxelKdTree: a voxel grid of voxel_m, then exact neighbours from a k-d tree, as PCL does.
  enum class OutlierSearch { kImageWindow, kVoxelKdTree };
  OutlierSearch sor_search = OutlierSearch::kImageWindow;
  int sor_window = 6;  // samples each way: a 13 x 13 window, widened to 25 x 25 where sparse

  // Empty when consistent, else a line per problem naming the field.
  std::vector<std::string> problems() const;
};

// detections[i] and clouds[i] are the same user.
struct UserFrameResult {
  std::vector<PersonDetection> detections;           // camera frame
  std::vector<std::vector<Eigen::Vector3f>> clouds;  // camera frame, m, after erosion and SOR
  std::vector<std::size_t> pixels;                   // each user's pixels before erosion
  bool background_ready = false;                     // false while learning: no users then
};

struct UserStats {
  std::uint64_t frames = 0;           // segment() calls
  std::uint64_t bad_frames = 0;       // size mismatch or bad intrinsics: empty result
  std::uint64_t learning_frames = 0;  // frames spent learning the background
  std::uint64_t model_resets = 0;     // the resolution changed: background relearnt
  std::uint64_t invalid_pixels = 0;   // NaN, <= 0 or out of [min_depth_m, max_depth_m]
  std::uint64_t foreground_pixels = 0;
  std::uint64_t components_small = 0;       // fewer than the scaled min_pixels_vga
  std::uint64_t components_short = 0;       // top below min_user_height_m
  std::uint64_t components_over_limit = 0;  // beyond max_users
  std::uint64_t outliers_removed = 0;       // by SOR, all users
  std::uint64_t users = 0;                  // reported, all frames
};

class UserSegmenter {
 public:
  // Throws std::invalid_argument when the config has problems or the floor's normal is not a
  // finite unit vector.
  UserSegmenter(const UserConfig& config, const GroundPlane& floor_in_camera);

  UserFrameResult segment(const DepthFrame& frame);
  // The same, into a caller-kept result whose vectors are reused.
  void segment(const DepthFrame& frame, UserFrameResult& out);

  const UserStats& stats() const { return stats_; }
  const UserConfig& config() const { return config_; }
  // The learnt background depth of pixel (u, v), m; 0 where none is known yet.
  float background(int u, int v) const;

 private:
  struct Component {
    std::uint32_t begin = 0;  // into pixels_
    std::uint32_t end = 0;
    float max_height = 0;  // m above the floor, over the component's pixels
    int u_min = 0, u_max = 0, v_min = 0, v_max = 0;  // its pixels' bounding box
  };

  bool valid(const DepthFrame& frame) const;
  void reset_model(int width, int height);
  void update_background_and_foreground(const DepthFrame& frame, bool ready);
  void label_components(const DepthFrame& frame);
  bool make_user(const DepthFrame& frame, const Component& c, std::int32_t label,
                 PersonDetection& det, std::vector<Eigen::Vector3f>& cloud);
  // The user's eroded pixels as points: every one, or (stride > 1) those on the image grid's
  // every stride-th column and row, with their cells (u / stride, v / stride).
  void eroded_points(const DepthFrame& frame, const Component& c, std::int32_t label, int stride);
  int sample_stride(const DepthFrame& frame, const Component& c);

  UserConfig config_;
  GroundPlane floor_;
  UserStats stats_;

  int width_ = 0;
  int height_ = 0;
  std::uint64_t frames_seen_ = 0;  // valid frames since the model was reset
  // Per pixel: background depth (0 = unknown), the candidate depth that may replace it and how
  // many frames in a row it was seen.
  std::vector<float> background_;
  std::vector<float> candidate_;
  std::vector<std::uint16_t> candidate_count_;
  // Per frame, reused: foreground flags and heights, component labels (-1 none), per-column and
  // per-row back-projection factors, the pixels of all components in label order, the flood-fill
  // stack.
  std::vector<std::uint8_t> foreground_;
  std::vector<float> height_above_floor_;  // m, written for foreground pixels only
  std::vector<std::int32_t> labels_;
  std::vector<float> ray_x_;
  std::vector<float> ray_y_;
  std::vector<std::uint32_t> pixels_;
  std::vector<std::uint32_t> stack_;
  std::vector<Component> components_;
  std::vector<std::uint32_t> order_;
  std::vector<Eigen::Vector3f> scratch_cloud_;
  std::vector<std::array<std::int32_t, 2>> scratch_cells_;
  std::vector<float> scratch_depths_;
  geometry::OutlierRemovalWorkspace sor_;
  geometry::OrganisedOutlierWorkspace organised_sor_;
};

}  // namespace ptg::detection
