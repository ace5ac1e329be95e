#include "components/sim/core/truth.hpp"

#include <cmath>
#include <unordered_set>

namespace ptg::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Points of a capsule's surface spaced about `step` apart: rings along the cylinder, and
// latitude rings on the two hemispherical caps.
void sample_capsule(const Capsule& c, double step, std::vector<Eigen::Vector3f>& out) {
  const Eigen::Vector3d axis = c.b - c.a;
  const double length = axis.norm();
  const Eigen::Vector3d w =
      length > 1e-9 ? Eigen::Vector3d(axis / length) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u = w.unitOrthogonal();
  const Eigen::Vector3d v = w.cross(u);
  const int around = std::max(6, static_cast<int>(std::ceil(2 * kPi * c.radius / step)));
  const int along = static_cast<int>(std::ceil(length / step));
  for (int i = 0; i <= along; ++i) {
    const Eigen::Vector3d centre = c.a + axis * (along > 0 ? static_cast<double>(i) / along : 0.0);
    for (int k = 0; k < around; ++k) {
      const double phi = 2 * kPi * k / around;
      out.emplace_back((centre + c.radius * (std::cos(phi) * u + std::sin(phi) * v)).cast<float>());
    }
  }
  const int rings = std::max(2, static_cast<int>(std::ceil(kPi / 2 * c.radius / step)));
  for (const double side : {-1.0, 1.0}) {
    const Eigen::Vector3d centre = side < 0 ? c.a : c.b;
    for (int r = 1; r <= rings; ++r) {
      const double theta = kPi / 2 * r / rings;  // from the equator to the pole
      const double ring_radius = c.radius * std::cos(theta);
      const int n = std::max(1, static_cast<int>(std::ceil(2 * kPi * ring_radius / step)));
      for (int k = 0; k < n; ++k) {
        const double phi = 2 * kPi * k / n;
        out.emplace_back((centre + ring_radius * (std::cos(phi) * u + std::sin(phi) * v) +
                          side * c.radius * std::sin(theta) * w)
                             .cast<float>());
      }
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3f> body_surface(const PersonState& person, double voxel_m,
                                          std::size_t max_points) {
  std::vector<Eigen::Vector3f> dense;
  for (const auto& part : body_parts(person)) sample_capsule(part.shape, voxel_m / 2, dense);
  // One point per voxel: the first that falls in it.
  std::unordered_set<std::uint64_t> taken;
  std::vector<Eigen::Vector3f> out;
  const auto key = [&](const Eigen::Vector3f& p) {
    auto cell = [&](float x) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / voxel_m)) +
                                        (1 << 20)) &
             0x1FFFFFU;
    };
    return cell(p.x()) | (cell(p.y()) << 21U) | (cell(p.z()) << 42U);
  };
  for (const auto& p : dense) {
    if (taken.insert(key(p)).second) out.push_back(p);
  }
  if (out.size() > max_points) out.resize(max_points);
  return out;
}

bool camera_sees(const Camera& camera, const Eigen::Vector3d& world) {
  return camera_sees(camera, camera.pose, world);
}

bool camera_sees(const Camera& camera, const Eigen::Isometry3d& world_T_camera,
                 const Eigen::Vector3d& world) {
  const Intrinsics& k = camera.depth.width > 0 ? camera.depth : camera.rgb;
  const Eigen::Vector3d p = world_T_camera.inverse() * world;
  const double range = p.norm();
  if (p.z() <= 0 || range < camera.min_range_m || range > camera.max_range_m) return false;
  const double u = k.fx * p.x() / p.z() + k.cx;
  const double v = k.fy * p.y() / p.z() + k.cy;
  return u >= 0 && v >= 0 && u < k.width && v < k.height;
}

std::vector<SimulatedDetection> simulate_detections(const std::vector<PersonState>& people,
                                                    const DetectionNoise& noise, std::uint64_t seed,
                                                    std::uint64_t frame) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + frame * 0xBF58476D1CE4E5B9ULL + 1);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<SimulatedDetection> out;
  for (const auto& p : people) {
    if (!p.present) continue;
    if (uniform(rng) < noise.miss_rate) continue;
    SimulatedDetection d;
    d.truth_id = p.id;
    d.height_m = p.height_m + noise.height_sigma_m * gauss(rng);
    d.centroid = {p.xy.x() + noise.position_sigma_m * gauss(rng),
                  p.xy.y() + noise.position_sigma_m * gauss(rng), d.height_m / 2};
    d.confidence = 0.7 + 0.3 * uniform(rng);
    out.push_back(d);
  }
  std::poisson_distribution<int> false_count(std::max(noise.false_positives, 1e-9));
  const int n = noise.false_positives > 0 ? false_count(rng) : 0;
  const auto& r = noise.region;
  for (int i = 0; i < n; ++i) {
    SimulatedDetection d;
    d.height_m = 1.2 + 0.7 * uniform(rng);
    d.centroid = {r[0] + (r[2] - r[0]) * uniform(rng), r[1] + (r[3] - r[1]) * uniform(rng),
                  d.height_m / 2};
    d.confidence = 0.2 + 0.5 * uniform(rng);  // false ones are less sure, on average
    out.push_back(d);
  }
  return out;
}

}  // namespace ptg::sim
