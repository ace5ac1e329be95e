#include "tools/pteval/tof_replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <stdexcept>

#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/motion.hpp"
#include "components/sim/core/render.hpp"
#include "components/sim/core/truth.hpp"
#include "components/util/core/voxel_grid.hpp"

namespace ptg::tof {

namespace {

constexpr double kNsPerS = 1e9;

// The row of pixel i in an image `width` wide (an integer division, on purpose).
std::size_t row_of(std::size_t i, int width) {
  return i / static_cast<std::size_t>(width);
}

std::int64_t to_ns(double t) {
  return static_cast<std::int64_t>(std::llround(t * kNsPerS));
}

struct PendingTruth {
  double t = 0;  // when it was true
  std::vector<GroundTruthPerson> people;
};

// What a depth camera sees of each person at t: its person-labelled pixels in 3-D (world).
std::vector<GroundTruthPerson> seen_by(sim::CameraSimulator& camera, double t, double voxel_m) {
  camera.depth(t);
  const auto& r = camera.last_depth_rendering();
  const auto& in = camera.camera().depth;
  const Eigen::Isometry3f pose = camera.camera().pose.cast<float>();
  std::map<std::uint16_t, std::vector<Eigen::Vector3f>> points;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!sim::label::is_person(r.labels[i]) || !std::isfinite(r.z[i])) continue;
    const auto u = static_cast<double>(i % static_cast<std::size_t>(r.width));
    const auto v = static_cast<double>(row_of(i, r.width));
    const double z = r.z[i];
    const Eigen::Vector3f p(static_cast<float>((u - in.cx) / in.fx * z),
                            static_cast<float>((v - in.cy) / in.fy * z), static_cast<float>(z));
    points[r.labels[i]].push_back(pose * p);
  }
  std::vector<GroundTruthPerson> out;
  out.reserve(points.size());
  for (auto& [id, cloud] : points) {
    out.push_back({id, geometry::voxel_grid(cloud, static_cast<float>(voxel_m)).points});
  }
  return out;
}

std::vector<GroundTruthPerson> whole_bodies(const sim::Motion& motion, double t, double voxel_m) {
  std::vector<GroundTruthPerson> out;
  for (const auto& person : motion.people(t)) {
    if (!person.present) continue;
    out.push_back({person.id, sim::body_surface(person, voxel_m, 8192)});
  }
  return out;
}

}  // namespace

ReplayResult replay(const sim::Scenario& scenario, const ReplayOptions& options,
                    const std::function<void(double)>& progress, const ReplayInspector& inspect) {
  const auto* camera = scenario.camera(options.camera);
  if (camera == nullptr) {
    throw std::invalid_argument("scenario '" + scenario.name + "' has no camera '" +
                                options.camera + "'");
  }
  sim::CameraSimulator tof(scenario, options.camera);
  if (!tof.is_tof()) {
    throw std::invalid_argument("camera '" + options.camera + "' is a " +
                                sim::model_name(camera->model) + ", not a ToF camera");
  }
  std::optional<sim::CameraSimulator> truth_camera;
  if (!options.truth_camera.empty()) {
    if (scenario.camera(options.truth_camera) == nullptr) {
      throw std::invalid_argument("scenario '" + scenario.name + "' has no camera '" +
                                  options.truth_camera + "' (truth_camera)");
    }
    truth_camera.emplace(scenario, options.truth_camera);
    if (!truth_camera->has_depth()) {
      throw std::invalid_argument("truth camera '" + options.truth_camera +
                                  "' has no depth sensor");
    }
  }
  const sim::Motion motion(scenario);
  Propagator propagator(options.propagator);
  const auto& in = tof.camera().depth;
  const Eigen::Isometry3f world_T_camera = tof.camera().pose.cast<float>();
  const double end =
      options.duration_s > 0 ? options.start_s + options.duration_s : scenario.duration_s;

  ReplayResult result;
  std::deque<PendingTruth> pending;
  const double truth_period = 1.0 / options.ground_truth_hz;
  double next_truth = options.start_s;
  bool applied_once = false;
  std::vector<float> x, y;
  std::vector<std::uint8_t> truth_mask;
  std::vector<std::uint16_t> truth_ids;
  for (auto frame = tof.frame_at(options.start_s);; ++frame) {
    const double t = tof.frame_time(frame);
    if (t < options.start_s) continue;
    if (t > end) break;
    // The ground truth taken until now, each delivered once its delay has passed.
    while (next_truth <= t) {
      pending.push_back(
          {next_truth, truth_camera ? seen_by(*truth_camera, next_truth, options.truth_voxel_m)
                                    : whole_bodies(motion, next_truth, options.truth_voxel_m)});
      next_truth += truth_period;
    }
    while (!pending.empty() && pending.front().t + options.delay_s <= t) {
      const auto started = std::chrono::steady_clock::now();
      const auto applied =
          propagator.on_ground_truth(to_ns(pending.front().t), pending.front().people);
      if (applied == GroundTruthResult::kApplied) {
        applied_once = true;
        result.ground_truth_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::steady_clock::now() - started)
                                             .count());
      }
      pending.pop_front();
    }

    const auto image = tof.tof(t);
    const auto n = image.depth.size();
    x.resize(n);
    y.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto u = static_cast<double>(i % static_cast<std::size_t>(image.width));
      const auto v = static_cast<double>(row_of(i, image.width));
      const double z = image.depth[i];
      x[i] = static_cast<float>((u - in.cx) / in.fx * z);
      y[i] = static_cast<float>((v - in.cy) / in.fy * z);
    }
    auto input =
        organized_frame(to_ns(t), image.width, image.height, image.depth, image.amplitude, x, y);
    input.world_T_camera = world_T_camera;
    const auto started = std::chrono::steady_clock::now();
    const auto s = propagator.on_frame(input);
    const auto elapsed = std::chrono::steady_clock::now() - started;
    if (!s) continue;

    const auto& labels = tof.last_depth_rendering().labels;
    truth_mask.resize(n);
    truth_ids.resize(n);
    std::uint32_t truth_pixels = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool person = sim::label::is_person(labels[i]);
      truth_mask[i] = person ? 1 : 0;
      truth_ids[i] = person ? labels[i] : 0;
      truth_pixels += truth_mask[i];
    }
    if (inspect) inspect(*s, truth_ids);
    const auto w = static_cast<std::size_t>(image.width);
    const auto h = static_cast<std::size_t>(image.height);
    ReplayFrame f;
    f.t = t;
    f.counts = eval::count_pixels({w, h, s->mask}, {w, h, truth_mask});
    f.after_first_ground_truth = applied_once;
    f.processing_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(elapsed).count();
    f.truth_pixels = truth_pixels;
    const auto add = [](eval::PixelCounts& total, const eval::PixelCounts& c) {
      total.tp += c.tp;
      total.fp += c.fp;
      total.fn += c.fn;
    };
    add(result.all, f.counts);
    if (applied_once) add(result.after_first_truth, f.counts);
    result.frames.push_back(f);
    result.max_buffer_bytes = std::max(result.max_buffer_bytes, propagator.buffer_bytes());
    result.max_buffered_frames = std::max(result.max_buffered_frames, propagator.buffered_frames());
    if (progress) progress((t - options.start_s) / std::max(end - options.start_s, 1e-9));
  }
  result.stats = propagator.stats();
  return result;
}

}  // namespace ptg::tof
