// The ToF propagator (seed 000): the human point cloud on every frame of a fast ToF camera, from
// a ground truth (the Kinect path's human clouds) that arrives 1 to 10 s late.
//
// Two pipelines share one ring buffer of ToF frames (section 3.1):
// - a ToF frame: flow from the previous frame's amplitude, the previous probability map splatted
//   along it (3.4), refined (binarised, connected regions, flood fill on depth from each region's
//   centre of mass, masked by the background model's foreground, 3.5.1), outliers rejected (more
//   regions than targets: regions of the previous frame matched by 2-D and 3-D similarity, each
//   current region used once, 3.5.2) -> a Segmentation of that frame;
// - a ground truth: the buffered frame with the closest stamp, correspondences of its points to
//   the ground truth's (k-d tree of the downsampled cloud, distance threshold) -> probability 1,
//   a key frame; the background model updated with its depth, humans masked (3.2); the map
//   propagated forward through the buffer to the newest frame. Its work grows with the delay only.
//
// Per-pixel storage is compact so that 10 s at 160 fps of 160x120 stays under 256 MB: depth in
// millimetres (uint16), the flow into the frame in 1/64 px (2 x int16), the probability (uint8)
// and the target label (uint8): 8 bytes a pixel, 150 KiB a frame.
//
// Frames are in the camera's optical frame; each keeps its pose world_T_camera at its stamp, and
// ground truth (world frame) is brought into the camera of the frame it is matched to. Plain C++.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "components/tof/core/amplitude_flow.hpp"
#include "components/tof/core/background_model.hpp"

namespace ptg::tof {

struct PropagatorConfig {
  double max_delay_s = 10;        // ring buffer length: ground truth older than this is refused
  std::size_t max_frames = 1600;  // hard bound on buffered frames (10 s at 160 fps)
  FlowMethod flow = FlowMethod::kDis;
  double distance_m = 0.05;            // ground-truth correspondence threshold
  double ground_truth_voxel_m = 0.02;  // the ground truth is downsampled to this before its tree
  double match_tolerance_s = 0.05;   // a ground truth farther from every buffered frame is refused
  double max_frame_gap_s = 0.5;      // a longer gap between frames: no flow across it
  std::uint16_t saturation = 65535;  // amplitude at or above: the pixel is not a measurement
  double probability_threshold = 0.5;  // binarisation of the propagated map (3.5.1)
  // Flood fill: neighbours whose depth differs by less are joined. A top view steps 0.2-0.3 m from
  // a head to its shoulders; 0.06 m left the shoulders out (recall 0.81 against 0.85 at 0.3 m on
  // the demo's tof_top); the foreground mask, not the step, keeps the fill off the floor.
  double flood_step_m = 0.3;
  // Both at 160x120, scaled with the image's pixel count (a 64x48 camera: 2 and 3).
  std::size_t min_region_pixels = 15;  // smaller probable regions are noise
  std::size_t min_target_pixels = 20;  // a ground-truth person with fewer correspondences is not a
                                       // target of this camera
  std::uint32_t exclusion_dilation_px = 2;  // humans grown by this before masking the model
  double target_radius_m = 0.6;  // a target's regions farther from its main one are outliers
  // Seed 000 splats the map through the buffer as it is; 40 to 400 splats blur it below the
  // threshold (tof_lab, tof_0, 1 s: recall 0.900 as published, 0.979 binarised; 5 s: 0.482 and
  // 0.886), so each propagated frame is binarised as the refinement would (section 3.5.1).
  bool binarise_propagation = true;
  // Refinement inside the forward propagation, every this much buffered time; 0: never, as seed
  // 000 (tof_lab, tof_0, subset 2 recall at 5 s: 0.913 never, 0.987 every 0.1 s; at 10 s 0.566
  // and 0.963; the ground truth then costs 1.8 ms a second of delay at 160 fps, not 0.5).
  double refine_interval_s = 0.1;
  // Ground truth closer than 1 / this to the last one applied (by stamp) is skipped: each costs a
  // pass over the whole delay, 30 of them a second over 10 s at 160 fps would not keep up. 0: all.
  // Fewer cost nothing in accuracy (tof_lab, tof_0, 1 s: recall 0.979 with all 30 a second, 0.982
  // with 5): the frames between keep their own refinement.
  double max_ground_truth_hz = 5;
  // Not in seed 000: a person of the ground truth whom no pixel of a frame carries (outside the
  // view at the ground truth's stamp, or lost since) is predicted on at constant velocity for
  // this long after that stamp, and foreground pixels inside the predicted box seed a region of
  // that person. Someone walking into the view is then found as they enter, not a delay later
  // when the ground truth of the entry arrives (tof_lab_pair, pmd_0, 1 s, subset 2 recall:
  // 0.936 without; figures in the README). 0: off, as seed 000.
  double entry_prediction_s = 1.5;
  // The predicted box (the ground truth's bounding box, moved) grows by this, plus a quarter of
  // the distance predicted: a walking person does not keep a straight line.
  double entry_margin_m = 0.1;
  BackgroundConfig background;

  std::vector<std::string> problems() const;
};

// One ToF frame, as the camera gives it. Points are organized (width x height) in the camera's
// optical frame with z = depth; NaN = no measurement.
struct ToFInput {
  std::int64_t stamp_ns = 0;
  int width = 0;
  int height = 0;
  std::span<const float> depth;  // m along the optical axis
  std::span<const std::uint16_t> amplitude;
  std::span<const float> x, y, z;
  Eigen::Isometry3f world_T_camera = Eigen::Isometry3f::Identity();
};

// The usual organized ToF frame, whose z is its depth (pose: identity until set).
inline ToFInput organized_frame(std::int64_t stamp_ns, int width, int height,
                                std::span<const float> depth,
                                std::span<const std::uint16_t> amplitude, std::span<const float> x,
                                std::span<const float> y) {
  ToFInput in;
  in.stamp_ns = stamp_ns;
  in.width = width;
  in.height = height;
  in.depth = depth;
  in.amplitude = amplitude;
  in.x = x;
  in.y = y;
  in.z = depth;
  return in;
}

// One person of a ground truth frame, in the world frame.
struct GroundTruthPerson {
  std::uint32_t id = 0;
  std::vector<Eigen::Vector3f> points;
};

struct SegmentedRegion {
  std::uint32_t target_id = 0;                         // the ground truth's person id
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  // camera frame, m
  Eigen::Vector3f size = Eigen::Vector3f::Zero();      // axis-aligned extent, camera frame, m
  std::uint32_t pixel_count = 0;
  Eigen::Vector2f image_centre = Eigen::Vector2f::Zero();  // px
};

// The answer for one ToF frame: the extended tracking map, by target, in the camera's optical
// frame (the mask's pixels and the points stay paired, as in the simulator's truth masks).
struct Segmentation {
  std::int64_t stamp_ns = 0;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> mask;         // 0 nobody, k = regions[k - 1]
  std::vector<std::uint8_t> probability;  // the propagated map before refinement, x 255
  std::vector<SegmentedRegion> regions;
  std::vector<Eigen::Vector3f> points;                // the selected points, camera frame
  std::optional<std::int64_t> ground_truth_stamp_ns;  // the key frame the map rests on
  bool tracking = false;  // false until the first ground truth has been matched
};

enum class GroundTruthResult {
  kApplied,
  kOlderThanBuffer,  // counted, ignored
  kFromTheFuture,    // newer than every frame by more than the tolerance: clock skew
  kNoFrames,         // nothing buffered yet
  kNoMatch,          // between frames but farther than the tolerance from both (a gap)
  kThinned,          // within 1 / max_ground_truth_hz of the last one applied
};

struct PropagatorStats {
  std::uint64_t frames = 0;
  std::uint64_t frames_out_of_order = 0;
  std::uint64_t frames_refused = 0;  // sizes disagree
  std::uint64_t invalid_pixels = 0;  // NaN or non-positive depth
  std::uint64_t saturated_pixels = 0;
  std::uint64_t frame_gaps = 0;  // no flow across a gap
  std::uint64_t ground_truths = 0;
  std::uint64_t ground_truth_applied = 0;
  std::uint64_t ground_truth_too_old = 0;
  std::uint64_t ground_truth_future = 0;
  std::uint64_t ground_truth_unmatched = 0;
  std::uint64_t ground_truth_empty = 0;      // no person: the map clears
  std::uint64_t ground_truth_thinned = 0;    // skipped by max_ground_truth_hz
  std::uint64_t propagated_frames = 0;       // forward propagations through the buffer
  std::uint64_t propagated_refinements = 0;  // of those, refined (refine_interval_s)
  std::uint64_t regions_rejected = 0;        // outliers (3.5.2) and too-small regions
  std::uint64_t entries_predicted = 0;       // refinements seeded by a predicted person
  double last_ground_truth_skew_s = 0;       // how far in the future the last refused one was
};

class Propagator {
 public:
  explicit Propagator(const PropagatorConfig& config = {});  // throws std::invalid_argument

  // The ToF pipeline. Returns nullopt for a refused frame (sizes disagree, stamp not after the
  // newest: both counted).
  std::optional<Segmentation> on_frame(const ToFInput& frame);

  // The ground-truth pipeline: `people` as they were at `stamp_ns` (world frame). An empty list
  // clears the map from that frame on.
  GroundTruthResult on_ground_truth(std::int64_t stamp_ns,
                                    const std::vector<GroundTruthPerson>& people);

  const PropagatorStats& stats() const { return stats_; }
  const PropagatorConfig& config() const { return config_; }
  std::size_t buffered_frames() const { return frames_.size(); }
  std::size_t buffer_bytes() const;  // what the buffered frames hold
  std::int64_t oldest_stamp_ns() const;
  std::int64_t newest_stamp_ns() const;

 private:
  struct Frame {
    std::int64_t stamp_ns = 0;
    Eigen::Isometry3f world_T_camera = Eigen::Isometry3f::Identity();
    std::vector<std::uint16_t> depth_mm;  // 0 = none
    std::vector<std::int16_t> flow_q;     // flow from the previous frame into this one, 1/64 px
    std::vector<std::uint8_t> probability;
    std::vector<std::uint8_t> label;  // index into targets_ + 1, 0 = none
    bool has_flow = false;
  };
  struct Target {
    std::uint32_t id = 0;
    // Where the ground truth last put the person (entry_prediction_s): its box and velocity at
    // the key frame's stamp, world frame.
    Eigen::AlignedBox3f box;
    Eigen::Vector3f velocity = Eigen::Vector3f::Zero();
    std::int64_t stamp_ns = 0;
  };
  struct Sighting {
    std::int64_t stamp_ns = 0;
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  // world
  };
  struct TrackedRegion {
    std::uint8_t label = 0;
    Eigen::Vector2f image_centre = Eigen::Vector2f::Zero();
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();         // world: the cameras may move
    Eigen::Vector3f camera_centroid = Eigen::Vector3f::Zero();  // camera frame
    std::uint32_t pixels = 0;
  };

  Frame& push_frame(std::int64_t stamp_ns);
  // `binarise`: 255 where the splat reaches the threshold, 0 elsewhere (binarise_propagation).
  void splat(const Frame& from, Frame& to, bool binarise);
  void learn_rays(const ToFInput& frame);
  Eigen::Vector3f point_of(const Frame& f, std::size_t i) const;
  // The frame's depth in metres (NaN: no measurement) into depth_scratch_, for the background
  // model and the refinement.
  std::span<const float> metres_of(const Frame& f);
  std::vector<TrackedRegion> refine(Frame& frame, std::span<const float> depth_m,
                                    const std::vector<TrackedRegion>& previous);
  // entry_prediction_s: marks foreground pixels inside the predicted box of every target that
  // no pixel of `frame` carries. Needs foreground_ of this frame.
  void seed_predicted_targets(Frame& frame, std::span<const float> depth_m);
  Eigen::Vector3f velocity_of(std::uint32_t id, std::int64_t stamp_ns) const;
  Segmentation answer(const Frame& frame, const std::vector<TrackedRegion>& regions,
                      std::vector<std::uint8_t> probability) const;

  PropagatorConfig config_;
  // probability_threshold in the map's units (x 255, rounded up): a pixel at or above is found.
  std::uint8_t found_at_ = 0;
  PropagatorStats stats_;
  int width_ = 0;
  int height_ = 0;
  std::size_t min_region_pixels_ = 0;  // config's, scaled to this camera's size
  std::size_t min_target_pixels_ = 0;
  std::deque<Frame> frames_;
  std::vector<Frame> spare_;           // recycled storage of dropped frames
  std::vector<Eigen::Vector2f> rays_;  // per pixel (x/z, y/z), learnt from valid points
  std::vector<std::uint8_t> ray_known_;
  std::vector<std::uint8_t> previous_amplitude_;
  std::vector<std::uint8_t> amplitude_;
  std::vector<float> flow_;
  std::optional<AmplitudeFlow> flow_method_;
  std::optional<DepthBackgroundModel> background_;
  std::vector<Target> targets_;
  std::map<std::uint32_t, std::deque<Sighting>> sightings_;  // per person id, the last 2 s
  std::vector<TrackedRegion> previous_regions_;
  std::optional<std::int64_t> key_stamp_ns_;
  std::optional<std::int64_t> last_applied_ns_;
  bool tracking_ = false;
  // Scratch space, kept between frames.
  std::vector<float> weight_;
  std::vector<float> best_weight_;
  std::vector<std::uint8_t> best_label_;
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint8_t> foreground_;
  std::vector<std::int32_t> region_of_;
  std::vector<std::uint32_t> stack_;
  std::vector<float> depth_scratch_;
};

}  // namespace ptg::tof
