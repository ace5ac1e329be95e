// People detection from a depth camera on the ceiling looking down (seed 003 sections 2.4.1 and
// 2.4.2): heads are the regional maxima of the image of heights above the floor. Plain C++: the
// adapter turns DepthFrames from the driver into detections in the world frame.
//
// Pipeline, per frame (the seed's order):
//   1. Rescaling (2.4.1.1): subsample to the work size by blocks (below).
//   2. Linearization (2.4.1.2): the input is already metres; Kinect v1 raw disparity is converted
//      by kinect_disparity_to_metres() before it gets here.
//   3. Negation (2.4.1.3): the seed negates the depth image so that grey level grows with height
//      above the floor, which assumes the optical axis is vertical. Here every pixel is
//      back-projected and its height above the floor plane (given in the camera frame) is the
//      grey level: the same for a camera looking straight down, and right for a tilted one.
//   4. Interpolation (2.4.1.4): invalid pixels take the highest of their 8-neighbours, layer by
//      layer away from the valid pixels; fast method: a distance transform and one visit per
//      pixel in ascending distance (see topview::Morphology::fill_invalid).
//   5. Detection (2.4.2): threshold to [min_height_m, max_height_m] (outside -> 0, the floor);
//      area opening; h-maxima (reconstruction by dilation of f - h under f); regional maxima;
//      area, aspect and width filters; one PersonDetection per region kept.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "components/detector/core/depth_frame.hpp"
#include "components/detector/core/person_detection.hpp"

namespace ptg::detection {

// Kinect v1 raw 11-bit disparity to depth in metres, seed 003 eq. 2.1 (after Konolige &
// Mihelich 2011, "Technical description of Kinect calibration", ROS wiki kinect_calibration):
//   z = b f' / ((1/8) (d_off - d_raw)) = 8 b f' / (d_off - d_raw)
// with b = 0.075 m (IR projector to camera baseline), f' = 580 px (IR focal length at 640 x 480)
// and d_off = 1091.8. The seed's value of d_off did not survive the PDF extraction; 1091.8 is the
// least-squares fit of this formula to the seed's Table 6 (wall at known distances, whose
// distance column the extraction shifted by one row: 741 -> 1.0 m, 800 -> 1.2 m, ..., 1014 ->
// 4.5 m) and reproduces the seed's stated RMSE of 1.2 cm (Konolige & Mihelich quote about 1090
// for their unit). 2047 (no measurement), values above 2047 and values >= d_off give NaN.
inline constexpr double kKinectBaselineM = 0.075;
inline constexpr double kKinectFocalPx = 580.0;
inline constexpr double kKinectDisparityOffset = 1091.8;
inline constexpr std::uint16_t kKinectInvalidDisparity = 2047;
double kinect_disparity_to_metres(std::uint16_t raw);

// Seed 003 eq. 2.2, the empirical model of Magnenat (2010): z = k1 tan(d_raw / k2 + k3) with
// k1 = 0.1236 m, k2 = 2842.5, k3 = 1.1863 (RMSE 1.5 cm on Table 6). Same invalid values; also NaN
// where the tangent is not positive.
double kinect_disparity_to_metres_empirical(std::uint16_t raw);

// A whole raw frame through kinect_disparity_to_metres (a 2048-entry table), with the given
// intrinsics. A raw buffer whose size is not width * height is converted as it is: the detector
// counts and refuses the frame.
DepthFrame depth_frame_from_kinect_disparity(int width, int height,
                                             const std::vector<std::uint16_t>& raw, double fx,
                                             double fy, double cx, double cy);

struct TopviewConfig {
  // Work resolution, pixels. The input is split into work_width x work_height blocks (block
  // (x, y) covers input columns [x W / work_width, (x + 1) W / work_width), rows likewise, integer
  // division) and each block keeps its first valid pixel in raster order: for a 640 x 480 input
  // the seed's plain subsampling (the top-left pixel of each 2 x 2 block) whenever that pixel is
  // valid, and a measurement rather than a hole where another pixel of the block has one. An
  // input smaller than the work size is used at its own size (never upsampled). The intrinsics
  // scale with the size: fx' = fx w / W, cx' = cx w / W (the block's top-left pixel u = x W / w
  // maps to x exactly), fy' and cy' likewise.
  int work_width = 320;
  int work_height = 240;
  // h of the h-maxima: a head must rise this much above the saddle towards any higher maximum
  // (another person, shoulders do not count as they are lower), metres.
  double h_m = 0.15;
  // Threshold (seed 2.4.2): pixels lower than min_height_m (children, tables, chairs, the floor)
  // or higher than max_height_m above the floor become 0, the floor. Metres.
  double min_height_m = 1.0;
  double max_height_m = 2.3;
  // At 320 x 240: the area opening removes connected foreground (after the threshold) smaller
  // than this, and a regional maximum smaller than this is no head. Pixels; for another work
  // size w x h it scales with the pixel count: min_area_px * (w h) / (320 * 240).
  double min_area_px = 150;
  // A regional maximum's aspect ratio: sqrt(lambda_min / lambda_max) of the covariance of its
  // pixel coordinates (the short to long axis of the ellipse with the same second moments; 1 for
  // a disc, independent of the region's orientation, which a bounding box is not). Below this it
  // is too elongated for a head (the top of a door, a shelf edge). In [0, 1].
  double min_aspect = 0.4;
  // Not in the seed: a regional maximum wider than this (width_m below) is a flat object above
  // min_height_m (a counter, a high shelf), not a head. Metres; 0 disables the filter.
  double max_width_m = 1.0;

  // Empty when consistent, else a line per problem naming the field.
  std::vector<std::string> problems() const;
  // min_area_px scaled to a work size of w x h pixels.
  double min_area_for(int w, int h) const;
};

struct TopviewStats {
  std::uint64_t frames = 0;          // detect() calls
  std::uint64_t invalid_frames = 0;  // refused: bad size, size mismatch, bad intrinsics
  std::uint64_t filled_pixels = 0;   // invalid work pixels given a value by the interpolation
  std::uint64_t regions = 0;         // regional maxima after h-maxima, before the filters
  std::uint64_t rejected_area = 0;
  std::uint64_t rejected_aspect = 0;
  std::uint64_t rejected_width = 0;
  std::uint64_t detections = 0;
  std::uint64_t excluded_pixels = 0;  // inside an excluded box: floor (last frame)
};

// The morphological building blocks on row-major float images of width x height pixels,
// 8-connected, exposed for tests and the benchmark.
namespace topview {

// Keeps its scratch buffers between calls (no allocation once grown).
class Morphology {
 public:
  // Interpolation of seed 003 section 2.4.1.4: every pixel with valid[p] == 0 gets the maximum of
  // the pixels around it that were known one layer earlier, layer after layer outwards from the
  // valid pixels (the seed's successive conditional dilations, each pixel changed once). Fast
  // method: the chessboard distance transform of the invalid pixels (Borgefors 1986, the two-pass
  // chamfer with 3 x 3 mask and unit weights, exact for this distance), a counting sort by
  // distance, and one visit per invalid pixel in ascending distance that takes the maximum over
  // its 8-neighbours of smaller distance. (Borgefors' 3-4 weights would order pixels of one
  // layer differently and make the result depend on the order of ties; unit weights reproduce
  // the seed's layers exactly.) valid[] becomes 1 where filled. With no valid pixel at all,
  // nothing can be filled: those pixels are set to 0 and stay invalid. Returns the pixels filled.
  std::size_t fill_invalid(int width, int height, std::vector<float>& image,
                           std::vector<std::uint8_t>& valid);

  // Morphological reconstruction by dilation of `marker` under `mask` (marker <= mask
  // pixelwise; the result overwrites marker): the supremum of the geodesic dilations. Vincent's
  // hybrid algorithm (1993): a raster and an anti-raster scan, then FIFO propagation from the
  // pixels that can still raise a neighbour. Exact: the values are copied, never computed.
  void reconstruct(int width, int height, std::vector<float>& marker,
                   const std::vector<float>& mask);

 private:
  std::vector<int> dist_, order_, bucket_;
  std::vector<int> ring_;
  std::vector<float> pad_marker_, pad_mask_;
};

namespace reference {
// The seed's straightforward methods, for checking the fast ones: the same results.
std::size_t fill_invalid(int width, int height, std::vector<float>& image,
                         std::vector<std::uint8_t>& valid);
void reconstruct(int width, int height, std::vector<float>& marker, const std::vector<float>& mask);
}  // namespace reference

}  // namespace topview

class TopviewHeadDetector {
 public:
  // floor_in_camera: the floor in the camera's optical frame, normal up (towards the camera), so
  // floor_in_camera.d is the camera's height above the floor (e.g. from find_planes and
  // choose_ground). Throws std::invalid_argument for config problems, a zero or non-finite
  // normal (it is normalised), or d <= 0 (the camera is not above the floor).
  TopviewHeadDetector(const TopviewConfig& config, const GroundPlane& floor_in_camera);

  // The heads in the frame, in the camera's optical frame, in raster order of the regions'
  // first pixels. A bad frame (width or height <= 0, metres.size() != width * height, intrinsics
  // not finite or fx, fy <= 0) gives no detections and is counted; never throws.
  //   top: the back-projected highest pixel of the region (of the interpolated height image);
  //   centroid: the mean back-projected point of the region's pixels (interpolated pixels are
  //     placed where their ray meets their height);
  //   bottom: the centroid projected onto the floor; height_m: the top's height above the floor;
  //   width_m: 4 sqrt(largest eigenvalue) of the covariance of the region's points projected on
  //     the floor (the long axis of the equal-moments ellipse: the diameter for a disc);
  //   confidence: in (0, 1], min(1, area / (2 min_area)) * aspect: 1 for a round region of at
  //     least twice the minimum area, less for small or elongated ones. The seed has none;
  //   distance_m: |centroid|.
  std::vector<PersonDetection> detect(const DepthFrame& frame);
  // Structure that is never a head (a door frame, a lintel, shelves): axis-aligned boxes in the
  // frame `frame_T_camera` maps the camera's points into (the world). Their pixels count as
  // floor, so that neither they nor the invalid pixels beside them (too near the camera) become
  // regional maxima. Replaces the previous ones.
  void set_exclusions(const Eigen::Isometry3d& frame_T_camera,
                      const std::vector<Eigen::AlignedBox3d>& boxes);
  // The same into `out` (cleared first), so that a caller reusing `out` allocates nothing per
  // frame once the buffers have grown to the frame size and the number of people.
  void detect(const DepthFrame& frame, std::vector<PersonDetection>& out);

  // The same pipeline with the seed's straightforward morphology (interpolation by repeated 3 x 3
  // conditional dilations, reconstruction by repeated geodesic dilations until stable): the same
  // output, much slower. For tests and the benchmark. Counts in stats() like detect().
  void detect_reference(const DepthFrame& frame, std::vector<PersonDetection>& out);

  const TopviewStats& stats() const { return stats_; }
  const TopviewConfig& config() const { return config_; }
  const GroundPlane& floor() const { return floor_; }

  // The last frame's work-size images (empty before the first good frame), for tests and
  // debugging views: heights above the floor after interpolation, and the h-maxima output.
  int work_width() const { return ww_; }
  int work_height() const { return wh_; }
  const std::vector<float>& height_image() const { return height_; }
  const std::vector<float>& hmaxima_image() const { return recon_; }

 private:
  void run(const DepthFrame& frame, std::vector<PersonDetection>& out, bool reference);

  TopviewConfig config_;
  GroundPlane floor_;
  TopviewStats stats_;
  int ww_ = 0, wh_ = 0;
  Eigen::Isometry3f exclusion_T_camera_ = Eigen::Isometry3f::Identity();
  std::vector<Eigen::AlignedBox3f> exclusions_;
  // Work buffers, reused across frames.
  std::vector<float> depth_, height_, thresh_, recon_;
  std::vector<std::uint8_t> valid_;
  std::vector<int> label_, list_;
  std::vector<double> ray_x_, ray_y_;  // (u - cx) / fx per column, (v - cy) / fy per row
  std::vector<int> col0_, row0_;       // first input column (row) of each work column (row)
  topview::Morphology morph_;
};

}  // namespace ptg::detection
