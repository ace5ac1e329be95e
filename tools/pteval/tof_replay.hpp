// The ToF propagator on a simulated scenario, offline and deterministic: the ToF camera's frames
// at its own rate, the ground truth `delay_s` late, each frame's segmentation scored against the
// simulator's person labels of that very frame (seed 000's evaluation, section 4). Used by
// `pteval tof` and the propagator's accuracy test; no runtime, no DDS, simulated time.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "components/eval/core/mask_metrics.hpp"
#include "components/sim/core/scenario.hpp"
#include "components/tof/core/propagator.hpp"

namespace ptg::tof {

struct ReplayOptions {
  std::string camera;     // the ToF camera of the scenario
  double delay_s = 1;     // ground-truth delay
  double start_s = 0;     // scenario time of the first frame
  double duration_s = 0;  // 0: to the scenario's end
  double ground_truth_hz = 30;
  // "": the whole body of everyone present (sim.truth's human_clouds); a depth camera's name:
  // only what that camera sees of each person (its labelled pixels in 3-D), as a Kinect's user
  // clouds would give it.
  std::string truth_camera;
  double truth_voxel_m = 0.03;  // point spacing of the ground truth clouds
  PropagatorConfig propagator;
};

struct ReplayFrame {
  double t = 0;  // scenario time
  eval::PixelCounts counts;
  bool after_first_ground_truth = false;
  std::int64_t processing_ns = 0;  // on_frame, wall clock
  std::uint32_t truth_pixels = 0;
};

struct ReplayResult {
  eval::PixelCounts all;                // subset 1: every frame
  eval::PixelCounts after_first_truth;  // subset 2: frames after the first ground truth applied
  std::vector<ReplayFrame> frames;
  std::vector<std::int64_t> ground_truth_ns;  // on_ground_truth, wall clock, per applied one
  std::size_t max_buffer_bytes = 0;
  std::size_t max_buffered_frames = 0;
  PropagatorStats stats;
};

// Throws std::invalid_argument naming the camera when it is missing or not a ToF camera, or when
// truth_camera is not a depth camera of the scenario. `progress` (optional) hears the share done.
// `inspect` (optional) sees every frame's segmentation with the truth: each pixel's person id,
// 0 for nobody.
using ReplayInspector =
    std::function<void(const Segmentation&, const std::vector<std::uint16_t>& truth_ids)>;
ReplayResult replay(const sim::Scenario& scenario, const ReplayOptions& options,
                    const std::function<void(double)>& progress = {},
                    const ReplayInspector& inspect = {});

}  // namespace ptg::tof
