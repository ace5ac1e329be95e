// tracker.people's core under load: 50 people walking in a 20 x 20 m hall seen by 8 cameras at
// 30 Hz (each camera sees the people in its half of the hall, about 25), 10 s of messages per
// run. Prints the time per detection message, for the global (Hungarian) association and for
// seed 003's greedy method as the reference, side by side. Goal: under 0.2 ms.
//
//   build/release/tools/bench/ptg_bench_tracker
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "components/tracker/core/tracker.hpp"
#include "tools/bench/harness.hpp"

namespace {

using ptg::tracking::DetectionBatch;

constexpr int kPeople = 50;
constexpr int kCameras = 8;
constexpr double kRateHz = 30;
constexpr double kSeconds = 10;
constexpr double kHall = 20;

std::vector<DetectionBatch> make_stream() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  struct Walker {
    Eigen::Vector2d p, v;
  };
  std::vector<Walker> people(kPeople);
  for (auto& w : people) {
    w.p = {kHall * uniform(rng), kHall * uniform(rng)};
    const double a = 2 * std::numbers::pi * uniform(rng);
    w.v = 1.2 * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  const double dt = 1 / kRateHz;
  std::vector<DetectionBatch> stream;
  std::uint64_t seq = 0;
  for (int frame = 0; frame < static_cast<int>(kSeconds * kRateHz); ++frame) {
    for (auto& w : people) {
      w.p += dt * w.v;
      for (int axis = 0; axis < 2; ++axis) {
        if (w.p[axis] < 0 || w.p[axis] > kHall) w.v[axis] = -w.v[axis];  // walls
      }
    }
    for (int cam = 0; cam < kCameras; ++cam) {
      DetectionBatch b;
      b.stamp_ns = static_cast<std::int64_t>((frame * dt + cam * 0.003) * 1e9);
      b.source = "camera" + std::to_string(cam);
      b.sequence = seq++;
      // Camera c looks at one half of the hall (x or y, low or high): about 25 people each.
      const int axis = cam % 2;
      const bool high = (cam / 2) % 2 == 1;
      for (const auto& w : people) {
        if ((w.p[axis] > kHall / 2) != high || uniform(rng) < 0.05) continue;
        b.items.push_back(
            {{w.p.x() + 0.05 * gauss(rng), w.p.y() + 0.05 * gauss(rng), 0.9}, 1.75, 0.8});
      }
      stream.push_back(std::move(b));
    }
  }
  return stream;
}

std::size_t run(const std::vector<DetectionBatch>& stream, ptg::tracking::Association method) {
  ptg::tracking::TrackerConfig config;
  config.association = method;
  config.max_tracks = 256;
  ptg::tracking::MultiTargetTracker tracker(config);
  const auto tick = static_cast<std::int64_t>(1e9 / kRateHz);
  std::int64_t next_tick = tick;
  std::size_t tracks = 0;
  for (const auto& b : stream) {
    tracker.add(b, b.stamp_ns);
    if (b.stamp_ns >= next_tick) {
      tracks += tracker.advance(next_tick).tracks.size();
      next_tick += tick;
    }
  }
  return tracks;
}

}  // namespace

int main() {
  const auto stream = make_stream();
  std::size_t detections = 0;
  for (const auto& b : stream) detections += b.items.size();
  std::printf("%zu messages, %.1f detections per message, %d people, %d cameras at %.0f Hz\n",
              stream.size(), static_cast<double>(detections) / static_cast<double>(stream.size()),
              kPeople, kCameras, kRateHz);
  using ptg::tracking::Association;
  const auto greedy = ptg::bench::measure("greedy association (seed 003), reference", [&] {
    ptg::bench::keep(run(stream, Association::kGreedy));
  });
  const auto hungarian = ptg::bench::measure("Hungarian association (default)", [&] {
    ptg::bench::keep(run(stream, Association::kHungarian));
  });
  ptg::bench::print_table("tracker.people core, 10 s of messages per run", {greedy, hungarian});
  const auto per_message = [&](const ptg::bench::Measurement& m) {
    return m.median_us / static_cast<double>(stream.size()) / 1000.0;
  };
  std::printf("\n  per detection message: greedy %.4f ms, Hungarian %.4f ms (goal < 0.2 ms)\n",
              per_message(greedy), per_message(hungarian));
  return 0;
}
