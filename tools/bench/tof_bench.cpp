// The ToF propagator (seed 000) on one core, side by side in one run:
// - ToF frame processing at 160x120 (tof_p100) and 64x48 (pmd_s3) with TV-L1 as the paper
//   parameterises it (2 warps, 3 levels: the reference row), DIS and Farneback; the paper: about
//   230 ms at 160x120 and 39-46 ms at 64x48; goal < 5 ms at 160x120 (the camera's 160 fps);
// - ground-truth processing against the delay (1, 2, 5, 10 s of 160x120 frames at 160 fps in the
//   ring buffer): the paper's 45 ms + 1.7 ms per second of delay;
// - the latency from a frame's acquisition to its segmentation, against the ground truth's own.
// Frames and ground truth come from the simulator's tof_lab scene (configs/scenarios), rendered
// before timing; the person walks in view. OpenCV runs on one thread.
//
//   build/release/tools/bench/ptg_bench_tof
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <optional>
#include <vector>

#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/motion.hpp"
#include "components/sim/core/truth.hpp"
#include "components/sim/scenario_file.hpp"
#include "components/tof/core/propagator.hpp"
#include "tools/bench/harness.hpp"

namespace {

using ptg::tof::FlowMethod;
using ptg::tof::GroundTruthPerson;
using ptg::tof::Propagator;
using ptg::tof::PropagatorConfig;
using ptg::tof::ToFInput;

// The row of pixel i in an image `width` wide (an integer division, on purpose).
std::size_t row_of(std::size_t i, int width) {
  return i / static_cast<std::size_t>(width);
}

struct Recorded {
  int width = 0, height = 0;
  double fps = 0;
  std::vector<std::vector<float>> depth, x, y;
  std::vector<std::vector<std::uint16_t>> amplitude;
  std::vector<std::vector<GroundTruthPerson>> truth;                 // at each frame's time
  double latency_s = 0;                                              // the camera's own
  Eigen::Isometry3f world_T_camera = Eigen::Isometry3f::Identity();  // the ground truth is world
};

Recorded record(const ptg::sim::Scenario& scenario, const std::string& camera, double fps,
                double start_s, std::size_t frames) {
  ptg::sim::CameraSimulator sim(scenario, camera);
  const ptg::sim::Motion motion(scenario);
  const auto& in = sim.camera().depth;
  Recorded r;
  r.fps = fps;
  r.latency_s = sim.camera().latency_s;
  r.world_T_camera = sim.camera().pose.cast<float>();
  for (std::size_t k = 0; k < frames; ++k) {
    const double t = start_s + static_cast<double>(k) / fps;
    auto image = sim.tof(t);
    r.width = image.width;
    r.height = image.height;
    std::vector<float> x(image.depth.size()), y(image.depth.size());
    for (std::size_t i = 0; i < image.depth.size(); ++i) {
      const auto u = static_cast<double>(i % static_cast<std::size_t>(image.width));
      const auto v = static_cast<double>(row_of(i, image.width));
      x[i] = static_cast<float>((u - in.cx) / in.fx * image.depth[i]);
      y[i] = static_cast<float>((v - in.cy) / in.fy * image.depth[i]);
    }
    std::vector<GroundTruthPerson> truth;
    for (const auto& p : motion.people(t)) {
      if (p.present) truth.push_back({p.id, ptg::sim::body_surface(p, 0.03, 8192)});
    }
    r.depth.push_back(std::move(image.depth));
    r.amplitude.push_back(std::move(image.amplitude));
    r.x.push_back(std::move(x));
    r.y.push_back(std::move(y));
    r.truth.push_back(std::move(truth));
  }
  return r;
}

ToFInput input(const Recorded& r, std::size_t k, std::int64_t stamp_ns) {
  const auto i = k % r.depth.size();
  auto in = ptg::tof::organized_frame(stamp_ns, r.width, r.height, r.depth[i], r.amplitude[i],
                                      r.x[i], r.y[i]);
  in.world_T_camera = r.world_T_camera;
  return in;
}

std::int64_t period_ns(const Recorded& r) {
  return std::llround(1e9 / r.fps);
}

// A benchmark of tracking that tracks nothing measures an empty map: stop there.
void require_tracking(const std::optional<ptg::tof::Segmentation>& s, const char* what) {
  if (s && !s->regions.empty()) return;
  std::fprintf(stderr, "ptg_bench_tof: %s: the ground truth marked nobody in the ToF frame\n",
               what);
  std::exit(1);
}

// on_frame while tracking: a ground truth applied first, then frame after frame in order.
ptg::bench::Measurement frame_time(const std::string& name, const Recorded& r, FlowMethod flow) {
  PropagatorConfig config;
  config.flow = flow;
  Propagator p(config);
  std::int64_t k = 0;
  for (; k < 4; ++k) p.on_frame(input(r, static_cast<std::size_t>(k), k * period_ns(r)));
  p.on_ground_truth(3 * period_ns(r), r.truth[3]);
  require_tracking(p.on_frame(input(r, static_cast<std::size_t>(k), k * period_ns(r))),
                   name.c_str());
  ++k;
  return ptg::bench::measure(name, [&] {
    const auto s = p.on_frame(input(r, static_cast<std::size_t>(k), k * period_ns(r)));
    ptg::bench::keep(s);
    ++k;
  });
}

}  // namespace

int main() {
  cv::setNumThreads(1);
  const auto scenario = ptg::sim::load_scenario_or_throw(std::filesystem::path(PTG_SOURCE_DIR) /
                                                         "configs/scenarios/tof_lab.yaml");
  std::printf("Rendering tof_lab: tof_0 (160x120) at 160 fps for 10.5 s, pmd_0 (64x48)...\n");
  const auto p100 = record(scenario, "tof_0", 160, 4.0, 1680);
  const auto pmd = record(scenario, "pmd_0", 20, 4.0, 200);

  std::vector<ptg::bench::Measurement> rows;
  rows.push_back(
      frame_time("160x120 TV-L1 (seed 000: 2 warps, 3 levels)", p100, FlowMethod::kTvl1));
  rows.push_back(frame_time("160x120 DIS (default)", p100, FlowMethod::kDis));
  rows.push_back(frame_time("160x120 Farneback", p100, FlowMethod::kFarneback));
  ptg::bench::print_table(
      "ToF frame processing, one core (paper: ~230 ms at 160x120; goal < 5 ms = 160 fps)", rows);
  const double fast_ms = rows[1].median_us / 1000;

  std::vector<ptg::bench::Measurement> small;
  small.push_back(frame_time("64x48 TV-L1 (seed 000)", pmd, FlowMethod::kTvl1));
  small.push_back(frame_time("64x48 DIS", pmd, FlowMethod::kDis));
  small.push_back(frame_time("64x48 Farneback", pmd, FlowMethod::kFarneback));
  ptg::bench::print_table("ToF frame processing at 64x48 (paper: 39-46 ms)", small);

  // Ground truth: the buffer holds `delay` s of 160 fps frames; one ground truth of the oldest
  // of them is matched, learnt and propagated to the newest. The flow is computed per frame on
  // arrival, so the method does not enter this figure.
  std::printf(
      "\nGround-truth processing against the delay, 160x120 at 160 fps (paper: 45 ms + "
      "1.7 ms per second of delay at 64x48, 6 fps)\n");
  std::printf("  %-10s %10s %12s %10s %26s\n", "delay s", "frames", "median ms", "p90 ms",
              "median ms, seed 000 only");
  // Beside the propagator as configured, the same without this project's additions that cost
  // time per ground truth (entry prediction, refinement inside the propagation), as the
  // reference.
  const auto ground_truth_ms = [&](double delay, bool as_seed) {
    PropagatorConfig config;
    config.max_ground_truth_hz = 0;
    config.max_delay_s = 12;
    config.max_frames = 2000;
    if (as_seed) {
      config.entry_prediction_s = 0;
      config.refine_interval_s = 0;
    }
    Propagator p(config);
    const auto frames = static_cast<std::size_t>(delay * p100.fps) + 1;
    for (std::size_t k = 0; k < frames; ++k) {
      p.on_frame(input(p100, k, static_cast<std::int64_t>(k) * period_ns(p100)));
    }
    const auto m = ptg::bench::measure("gt", [&] {
      const auto result = p.on_ground_truth(0, p100.truth[0]);
      if (result != ptg::tof::GroundTruthResult::kApplied) std::abort();
      ptg::bench::keep(result);
    });
    require_tracking(
        p.on_frame(input(p100, frames, static_cast<std::int64_t>(frames) * period_ns(p100))),
        "ground truth");
    return std::pair{m, frames};
  };
  std::vector<double> delays{1, 2, 5, 10}, medians;
  for (const double delay : delays) {
    const auto [m, frames] = ground_truth_ms(delay, false);
    const auto [seed, unused] = ground_truth_ms(delay, true);
    medians.push_back(m.median_us / 1000);
    std::printf("  %-10.0f %10zu %12.2f %10.2f %26.2f\n", delay, frames, m.median_us / 1000,
                m.p90_us / 1000, seed.median_us / 1000);
  }
  // Least squares: ms = a + b * delay.
  const double n = static_cast<double>(delays.size());
  const double sx = std::accumulate(delays.begin(), delays.end(), 0.0);
  const double sy = std::accumulate(medians.begin(), medians.end(), 0.0);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < delays.size(); ++i) {
    sxx += delays[i] * delays[i];
    sxy += delays[i] * medians[i];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double a = (sy - b * sx) / n;
  std::printf("  fit: %.2f ms + %.2f ms per second of delay (%.3f ms per buffered frame)\n", a, b,
              b / p100.fps);

  std::printf(
      "\nLatency from acquisition to segmentation: the camera's %.0f ms + %.2f ms "
      "processing (DIS, median)\n",
      p100.latency_s * 1000, fast_ms);
  for (const double delay : delays) {
    std::printf("  ground truth %4.0f s late: %6.0fx sooner\n", delay,
                delay / (p100.latency_s + fast_ms / 1000));
  }
  std::printf("(seed 000: 3x-33x, from 240 ms camera latency + 39 ms processing)\n");
  return 0;
}
