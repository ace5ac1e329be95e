// The top-view head detector (seed 003) on one core: a 640 x 480 depth frame of 4 people under a
// camera 2.8 m above the floor looking straight down (ray-cast here: ellipsoid head, shoulders and
// torso per person, 3 mm depth noise, 5% of the pixels without a measurement), subsampled to the
// 320 x 240 work size. Prints the time per frame and the frame rate of the fast pipeline
// (distance-transform interpolation, hybrid reconstruction) and of the same pipeline with the
// seed's straightforward morphology (repeated conditional / geodesic dilations) side by side.
// Goal: > 500 fps. Single thread, plain main.
//
//   build/release/tools/bench/ptg_bench_topview
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "components/detector/core/topview_heads.hpp"
#include "tools/bench/harness.hpp"

namespace {

using ptg::detection::DepthFrame;
using ptg::detection::GroundPlane;
using ptg::detection::PersonDetection;
using ptg::detection::TopviewHeadDetector;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCameraHeight = 2.8;

struct Ellipsoid {
  Eigen::Vector3d centre, axes;  // world (z up, floor z = 0), semi-axes, m
  double yaw;
};

double hit(const Ellipsoid& e, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(-e.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d oo = (rot * (o - e.centre)).cwiseQuotient(e.axes);
  const Eigen::Vector3d dd = (rot * d).cwiseQuotient(e.axes);
  const double a = dd.squaredNorm(), b = oo.dot(dd), c = oo.squaredNorm() - 1;
  const double disc = b * b - a * c;
  if (disc < 0) return kInf;
  const double s = (-b - std::sqrt(disc)) / a;
  return s > 0 ? s : kInf;
}

struct Person {
  double x, y, height, yaw;
};

// The camera looks straight down: its x axis is the world's x, its y the world's -y, z down.
DepthFrame render(const std::vector<Person>& people, int w, int h) {
  std::vector<Ellipsoid> parts;
  for (const auto& p : people) {
    const Eigen::Vector3d at(p.x, p.y, 0);
    const double torso = (p.height - 0.32) / 2;
    parts.push_back({at + Eigen::Vector3d(0, 0, p.height - 0.12), {0.08, 0.10, 0.12}, p.yaw});
    parts.push_back({at + Eigen::Vector3d(0, 0, p.height - 0.32), {0.23, 0.12, 0.09}, p.yaw});
    parts.push_back({at + Eigen::Vector3d(0, 0, torso), {0.17, 0.11, torso + 0.02}, p.yaw});
  }
  DepthFrame f;
  f.width = w;
  f.height = h;
  f.fx = f.fy = (w / 2.0) / std::tan(58.5 / 2 * std::numbers::pi / 180);
  f.cx = (w - 1) / 2.0;
  f.cy = (h - 1) / 2.0;
  f.metres.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0, 0.003);
  std::uniform_real_distribution<double> uniform(0, 1);
  const Eigen::Vector3d origin(0, 0, kCameraHeight);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d((u - f.cx) / f.fx, -(v - f.cy) / f.fy, -1.0);  // world direction
      double s = kCameraHeight;                                              // the floor
      for (const auto& e : parts) s = std::min(s, hit(e, origin, d));
      f.metres[static_cast<std::size_t>(v * w + u)] = uniform(rng) < 0.05
                                                          ? std::numeric_limits<float>::quiet_NaN()
                                                          : static_cast<float>(s + noise(rng));
    }
  }
  return f;
}

}  // namespace

int main() {
  const std::vector<Person> people{{-0.30, -0.20, 1.60, 0.3},
                                   {0.25, -0.18, 1.72, 1.2},
                                   {-0.28, 0.22, 1.85, 0.0},
                                   {0.32, 0.20, 1.93, 2.0}};
  const DepthFrame frame = render(people, 640, 480);
  const GroundPlane floor{-Eigen::Vector3d::UnitZ(), kCameraHeight};
  std::printf(
      "input: synthetic 640 x 480 depth frame, camera %.1f m above the floor looking down, "
      "fx %.1f px;\n       %zu people (heights 1.60 1.72 1.85 1.93 m), 3 mm noise, 5%% "
      "holes; work size 320 x 240, default TopviewConfig; one thread\n",
      kCameraHeight, frame.fx, people.size());

  TopviewHeadDetector fast({}, floor);
  TopviewHeadDetector slow({}, floor);
  std::vector<PersonDetection> a, b;
  fast.detect(frame, a);
  slow.detect_reference(frame, b);
  std::printf("detections: fast %zu, reference %zu\n", a.size(), b.size());
  for (const auto& d : a) {
    std::printf(
        "  head at (%+.3f, %+.3f) m from the optical axis, height %.3f m, width %.2f m, "
        "confidence %.2f\n",
        d.bottom.x(), -d.bottom.y(), d.height_m, d.width_m, d.confidence);
  }

  const auto ref = ptg::bench::measure("reference (iterative dilations)", [&] {
    slow.detect_reference(frame, b);
    ptg::bench::keep(b);
  });
  const auto ours = ptg::bench::measure("fast (distance transform, hybrid reconstruction)", [&] {
    fast.detect(frame, a);
    ptg::bench::keep(a);
  });
  ptg::bench::print_table("top-view heads, 640 x 480 -> 320 x 240, per frame", {ref, ours});
  std::printf("\n  %-52s %9.3f ms/frame %9.0f fps\n", ref.name.c_str(), ref.median_us / 1000,
              1e6 / ref.median_us);
  std::printf("  %-52s %9.3f ms/frame %9.0f fps\n", ours.name.c_str(), ours.median_us / 1000,
              1e6 / ours.median_us);
  std::printf("  speed-up: %.1fx (goal: > 500 fps for the fast pipeline)\n",
              ref.median_us / ours.median_us);
  return 0;
}
