// ptg_bench_sim: how fast the simulator renders, one thread, against a reference in the same run.
//
//   ptg_bench_sim [--scenario FILE] [--frames N] [--camera NAME]
//
// The scenario (default configs/scenarios/demo.yaml) gets two more people walking about, so
// that five people are in the room. For each camera: milliseconds per frame
// (median over N frames at distinct instants, default 60) of each sensor's frame (depth with
// its noise model; rgb with blur and noise; ToF depth and amplitude), and the same frame from a
// reference renderer that casts the whole scene for every frame (no cached static room, no
// per-body image bounds): the ratio is what the cache and the bounds buy. Then the real-time
// factor of the scenario: scenario seconds rendered per CPU second, with every camera at the
// scenario's rate and at its device's default rate (Kinects and FullHD 30 Hz, ToF 40 Hz).
// --camera times that camera alone (for a profiler; the real-time lines then cover only it).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "components/sim/core/camera_sim.hpp"
#include "components/sim/scenario_file.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

template <class F>
double time_ms(F&& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

enum class Part { kDepth, kColour };

// One frame of one sensor of the camera, as its component makes it.
void frame(ptg::sim::CameraSimulator& sim, Part part, double t) {
  if (sim.is_tof()) {
    (void)sim.tof(t);
  } else if (part == Part::kDepth) {
    (void)sim.depth(t);
  } else {
    (void)sim.colour(t);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = "configs/scenarios/demo.yaml";
  int frames = 60;
  std::string only;  // --camera: empty for every camera
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--scenario") {
      file = argv[i + 1];
    } else if (a == "--frames") {
      frames = std::max(3, std::atoi(argv[i + 1]));
    } else if (a == "--camera") {
      only = argv[i + 1];
    } else {
      std::cerr << "usage: ptg_bench_sim [--scenario FILE] [--frames N] [--camera NAME]\n";
      return 1;
    }
  }
  auto scenario = ptg::sim::load_scenario_or_throw(file);
  for (int k = 0; k < 2; ++k) {
    ptg::sim::Person p;
    p.id = 900 + static_cast<std::uint32_t>(k);
    p.height_m = 1.6 + 0.2 * k;
    p.path.kind = ptg::sim::PathSpec::Kind::kRandomWalk;
    p.path.region = {1.0, 1.0, scenario.room.size.x() - 1, scenario.room.size.y() - 1};
    scenario.people.push_back(p);
  }
  std::printf("ptg_bench_sim: %s, %zu people, one thread, %d frames per camera\n", file.c_str(),
              scenario.people.size(), frames);
  std::printf("%-12s %-11s %-22s %10s %12s %8s\n", "camera", "model", "frame", "ms/frame",
              "reference ms", "ratio");
  double cpu_per_scenario_second = 0;
  double cpu_at_device_rates = 0;  // Kinects and FullHD at 30 Hz, ToF at its default 40 Hz
  for (const auto& cam : scenario.cameras) {
    if (!only.empty() && cam.name != only) continue;
    ptg::sim::CameraSimulator sim(scenario, cam.name);
    std::vector<Part> parts;
    if (cam.depth.width > 0) parts.push_back(Part::kDepth);
    if (cam.rgb.width > 0 && !sim.is_tof()) parts.push_back(Part::kColour);
    for (const Part part : parts) {
      std::vector<double> fast, reference;
      for (int f = 0; f < frames; ++f) {
        const double t = 0.5 + f * 0.37;
        fast.push_back(time_ms([&] { frame(sim, part, t); }));
      }
      // The reference: every frame cast from nothing (building a view is that cast), with the
      // same device models and a noise table made beforehand.
      const int reference_frames = std::max(3, frames / 10);
      const ptg::sim::NoiseTable noise(cam.seed);
      for (int f = 0; f < reference_frames; ++f) {
        const double t = 0.5 + f * 0.37;
        reference.push_back(time_ms([&] {
          ptg::sim::RenderedView r;
          const auto scene = ptg::sim::dynamic_scene(sim.motion(), t);
          const bool depth = part == Part::kDepth;
          const ptg::sim::View view(scenario, depth ? cam.depth : cam.rgb, cam.pose,
                                    {!depth, depth});
          view.render(scene, r);
          if (!depth) {
            (void)ptg::sim::colour_image(r, cam, noise, 0);
          } else if (sim.is_tof()) {
            (void)ptg::sim::tof_image(r, cam, noise, 0);
          } else if (cam.model == ptg::sim::CameraModel::kKinect2) {
            (void)ptg::sim::kinect2_depth(r, cam, noise, 0);
          } else {
            (void)ptg::sim::kinect1_depth(r, cam, noise, 0);
          }
        }));
      }
      const double ms = median(fast), ref = median(reference);
      const auto& in = part == Part::kDepth ? cam.depth : cam.rgb;
      char what[64];
      std::snprintf(what, sizeof what, "%dx%d %s", in.width, in.height,
                    sim.is_tof()           ? "depth+amplitude"
                    : part == Part::kDepth ? "depth"
                                           : "rgb");
      std::printf("%-12s %-11s %-22s %10.2f %12.2f %7.1fx\n", cam.name.c_str(),
                  ptg::sim::model_name(cam.model), what, ms, ref, ref / ms);
      cpu_per_scenario_second += ms / 1000 * cam.fps;
      cpu_at_device_rates += ms / 1000 * ptg::sim::model_defaults(cam.model).fps;
    }
  }
  std::printf(
      "every camera at its fps: %.2f CPU s per scenario second -> %.2fx real time on one "
      "core\n",
      cpu_per_scenario_second, 1 / cpu_per_scenario_second);
  std::printf(
      "every camera at its device's default rate: %.2f CPU s per scenario second -> %.2fx real "
      "time on one core\n",
      cpu_at_device_rates, 1 / cpu_at_device_rates);
  return 0;
}
