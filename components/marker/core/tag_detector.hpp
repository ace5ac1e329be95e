// The core of marker.tag_detector (seed 004): AprilTag 36h11 detection on 8-bit images
// through libapriltag, each tag's pose in the camera frame from OpenCV's IPPE_SQUARE with its
// covariance, and region-of-interest tracking (seed 004 section 4.0.1): search around the
// previous frame's tags first, the whole frame only when that finds less or at regular intervals.
// Plain C++: libapriltag and OpenCV stay inside the .cpp.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace ptg::marker {

// Pinhole intrinsics of the image the detector sees, optical frame (x right, y down, z forward).
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};  // OpenCV's plumb bob order: k1 k2 p1 p2 k3
  int width = 0, height = 0;           // the image size; 0: not checked by detect()
  // fx, fy > 0, every value finite, width and height both 0 or both > 0.
  bool valid() const;
  std::vector<std::string> problems() const;  // one line per problem, naming the field
};

struct TagDetectorConfig {
  double tag_size_m = 0.08;  // edge of the black square (libapriltag's tagsize)
  // libapriltag's quad_decimate: 1, 1.5 or an integer; it decimates by (int)factor but scales
  // the corners back by the float, so 2.5 would misplace every corner (image_u8_decimate).
  float decimate = 2;
  int threads = 1;  // libapriltag's worker threads
  // libapriltag's quad_sigma: Gaussian blur of the decimated image before segmentation. 0.8 is
  // apriltag.h's advice for noisy images: on the simulator's noisy FullHD frames it makes the full
  // scan 5x faster at the same detection rate (tools/bench/tag_bench.cpp); 0 is libapriltag's.
  double sigma = 0.8;
  bool refine_edges = true;  // snap the decimated quads' edges to the full-resolution gradient
  // Frames: a full-frame search at least this often (seed 004 4.0.1); 30 is a second at 30 fps:
  // a new tag elsewhere in the image waits that long, the cube's next face shows up in the
  // regions around the current one.
  int full_scan_every = 30;
  // A region of interest is the previous tags' bounding box grown on each side by this fraction
  // of its larger side, and by at least min_roi_margin_px.
  double roi_margin = 0.5;
  int min_roi_margin_px = 24;
  int max_hamming = 1;             // corrected bits accepted (libapriltag corrects up to 2)
  float min_decision_margin = 20;  // libapriltag's decision_margin below this: rejected
  // One line per problem, naming the field; empty when the configuration is usable.
  std::vector<std::string> problems() const;
};

struct TagObservation {
  int id = 0;
  int hamming = 0;
  float decision_margin = 0;
  // Full-image pixels in libapriltag's order: for an upright tag bottom-left, bottom-right,
  // top-right, top-left (counter-clockwise on the screen), the order of the ground-truth files in
  // ../shared/data/apriltag.
  std::array<Eigen::Vector2d, 4> corners_px{};
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  // The tag frame: origin at the tag's centre, x right and y up as the tag is printed, z out of
  // the tag towards the viewer (OpenCV's IPPE_SQUARE object frame).
  Eigen::Isometry3d camera_T_tag = Eigen::Isometry3d::Identity();
  // 6x6 row-major over (x y z rx ry rz): the translation in metres and the rotation vector
  // (axis-angle of camera_T_tag, radians). First order: cov = s^2 (J^T J)^-1 with J the Jacobian
  // of the 4 corners' projections (cv::projectPoints) and s = max(0.5 px, reprojection RMS).
  std::array<double, 36> covariance{};
  double reprojection_error_px = 0;  // RMS over the 4 corners
  // The other pose that fits a square's four corners (IPPE's second solution; the same pose
  // when there is none), and its likelihood against this one's under the covariance's corner
  // noise: w = L_other / (L_this + L_other), 0 (unambiguous) .. 0.5 (either). A small tag seen
  // face on is ambiguous, and the better fit may be the wrong one.
  Eigen::Isometry3d other_camera_T_tag = Eigen::Isometry3d::Identity();
  double other_pose_weight = 0;
};

// An observation whose other pose weighs more than this is counted ambiguous.
constexpr double kAmbiguousPoseWeight = 0.01;

struct TagDetectorStats {
  std::uint64_t frames = 0;
  std::uint64_t full_scans = 0;  // whole-frame searches, fallbacks included
  std::uint64_t roi_scans = 0;   // frames searched in regions of interest first
  std::uint64_t roi_misses = 0;  // ROI found fewer tags than the frame before: full scan too
  std::uint64_t rejected_margin = 0;
  std::uint64_t rejected_hamming = 0;
  std::uint64_t tags = 0;       // observations returned
  std::uint64_t ambiguous = 0;  // of those, other_pose_weight above kAmbiguousPoseWeight
};

// How the last frame was searched.
enum class Scan { kNone, kFull, kRoi, kRoiThenFull };

// A rectangle of pixels [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// An 8-bit image as a camera sends it: gray, rgb or bgr, rows `stride` bytes apart.
enum class PixelFormat { kGray8, kRgb8, kBgr8 };
struct ImageView {
  std::span<const std::uint8_t> data;
  int width = 0, height = 0;
  std::size_t stride = 0;  // bytes per row, >= width * channels
  PixelFormat format = PixelFormat::kGray8;
};

// Not thread-safe (libapriltag's detector is not): one instance per camera stream. Owns no
// threads itself; libapriltag's worker pool runs inside detect() when threads > 1.
class TagDetector {
 public:
  // Throws std::invalid_argument naming every bad field of either argument.
  TagDetector(const TagDetectorConfig& config, const CameraIntrinsics& intrinsics);
  ~TagDetector();
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // gray: width * height 8-bit pixels, row-major, stride = width. The tags of this frame, in
  // libapriltag's order. Throws std::invalid_argument on a size that does not match.
  std::vector<TagObservation> detect(std::span<const std::uint8_t> gray, int width, int height);
  // The same on a colour image: only the pixels searched are turned gray (rgb_to_gray's
  // weights), so a frame searched in its regions of interest costs their area, not the frame's.
  // Throws std::invalid_argument when the view's sizes do not hold its image.
  std::vector<TagObservation> detect(const ImageView& image);

  // Forgets the previous frame's tags: the next frame is a full scan (after a seek, a gap).
  void reset();

  const TagDetectorStats& stats() const;
  Scan last_scan() const;
  // The regions searched first in the last frame (empty for a plain full scan).
  const std::vector<PixelRect>& last_rois() const;
  const TagDetectorConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// rgb8 -> 8-bit gray with ITU-R BT.601 integer weights (77, 150, 29) / 256, rounded. Throws
// std::invalid_argument when the spans do not hold width * height pixels.
void rgb_to_gray(std::span<const std::uint8_t> rgb, int width, int height,
                 std::span<std::uint8_t> gray);

}  // namespace ptg::marker
