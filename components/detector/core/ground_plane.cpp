#include "components/detector/core/ground_plane.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

namespace ptg::detection {
namespace {

void require(std::vector<std::string>& problems, bool ok, const std::string& text) {
  if (!ok) problems.push_back(text);
}

// A uniform index in [0, n), n > 0, from mt19937 output by Lemire's multiply-shift (the standard
// library's distributions differ between implementations; this does not). The bias, at most
// n / 2^32, is irrelevant for sampling.
std::size_t draw(std::mt19937& rng, std::size_t n) {
  const std::uint64_t r = rng();
  return static_cast<std::size_t>((r * static_cast<std::uint64_t>(n)) >> 32);
}

// Orients n . p + d = 0 so that the camera origin is on the positive side (d > 0). A plane
// through the origin (d == 0) is oriented against the optical axis (n_z <= 0).
GroundPlane oriented(Eigen::Vector3d n, double d) {
  const double norm = n.norm();
  n /= norm;
  d /= norm;
  if (d < 0 || (d == 0 && n.z() > 0)) {
    n = -n;
    d = -d;
  }
  return {n, d};
}

struct Fit {
  GroundPlane plane;
  Eigen::Vector3d centroid;
};

// Least squares (total least squares: PCA) plane through the points: the centroid and the
// eigenvector of the scatter matrix with the smallest eigenvalue. nullopt below 3 points.
std::optional<Fit> fit_plane(const std::vector<Eigen::Vector3d>& pts,
                             const std::vector<std::size_t>& idx) {
  if (idx.size() < 3) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto i : idx) c += pts[i];
  c /= static_cast<double>(idx.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto i : idx) {
    const Eigen::Vector3d q = pts[i] - c;
    scatter.noalias() += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  if (eig.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d n = eig.eigenvectors().col(0);  // eigenvalues ascending
  if (!n.allFinite() || n.norm() < 0.5) return std::nullopt;
  return Fit{oriented(n, -n.dot(c)), c};
}

void collect_inliers(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::size_t>& from,
                     const GroundPlane& plane, double tol, std::vector<std::size_t>& out) {
  out.clear();
  for (const auto i : from) {
    if (std::abs(plane.signed_height(pts[i])) <= tol) out.push_back(i);
  }
}

double tilt_of(const GroundPlane& plane) {
  const double c = std::clamp(-plane.normal.z(), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

}  // namespace

std::vector<std::string> PlaneSearchConfig::problems() const {
  std::vector<std::string> p;
  require(p, std::isfinite(inlier_m) && inlier_m > 0, "inlier_m must be > 0 m");
  require(p, max_planes >= 1, "max_planes must be >= 1");
  require(p,
          std::isfinite(min_inlier_fraction) && min_inlier_fraction > 0 && min_inlier_fraction <= 1,
          "min_inlier_fraction must be in (0, 1]");
  require(p, iterations >= 1, "iterations must be >= 1");
  require(p, max_points >= 3, "max_points must be >= 3");
  require(p, refine_rounds >= 0, "refine_rounds must be >= 0");
  return p;
}

PlaneCandidate describe_plane(const GroundPlane& plane) {
  PlaneCandidate c;
  c.plane = oriented(plane.normal, plane.d);
  c.centroid = c.plane.project(Eigen::Vector3d::Zero());
  c.camera_height_m = c.plane.d;
  c.tilt_deg = tilt_of(c.plane);
  return c;
}

std::vector<PlaneCandidate> find_planes(const std::vector<Eigen::Vector3f>& points,
                                        const PlaneSearchConfig& config) {
  if (const auto problems = config.problems(); !problems.empty()) {
    std::string text = "plane search configuration:";
    for (const auto& p : problems) text += " " + p + ";";
    throw std::invalid_argument(text);
  }
  std::mt19937 rng(config.seed);

  // The finite points, then a uniform subsample of max_points of them (partial Fisher-Yates).
  std::vector<std::size_t> finite;
  finite.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) finite.push_back(i);
  }
  if (finite.size() > config.max_points) {
    for (std::size_t i = 0; i < config.max_points; ++i) {
      std::swap(finite[i], finite[i + draw(rng, finite.size() - i)]);
    }
    finite.resize(config.max_points);
    std::sort(finite.begin(), finite.end());  // the input's order, for cache friendliness
  }
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(finite.size());
  for (const auto i : finite) pts.push_back(points[i].cast<double>());

  const std::size_t total = pts.size();
  const auto min_inliers = static_cast<std::size_t>(
      std::max(3.0, std::ceil(config.min_inlier_fraction * static_cast<double>(total))));

  std::vector<std::size_t> remaining(total);
  for (std::size_t i = 0; i < total; ++i) remaining[i] = i;
  std::vector<std::size_t> inliers, best_inliers;
  std::vector<PlaneCandidate> out;

  while (out.size() < config.max_planes && remaining.size() >= min_inliers) {
    // RANSAC: the 3-point hypothesis with the most inliers among the remaining points.
    std::size_t best_count = 0;
    GroundPlane best;
    const std::size_t m = remaining.size();
    for (int it = 0; it < config.iterations; ++it) {
      const std::size_t a = draw(rng, m);
      std::size_t b = draw(rng, m - 1);
      if (b >= a) ++b;
      std::size_t c = draw(rng, m - 2);
      if (c >= std::min(a, b)) ++c;
      if (c >= std::max(a, b)) ++c;
      const Eigen::Vector3d& pa = pts[remaining[a]];
      const Eigen::Vector3d n = (pts[remaining[b]] - pa).cross(pts[remaining[c]] - pa);
      // Degenerate (nearly collinear) samples: the normal's length is twice the triangle's area.
      if (!(n.norm() > 1e-9)) continue;
      const GroundPlane h = oriented(n, -n.dot(pa));
      std::size_t count = 0;
      for (const auto i : remaining) {
        count += std::abs(h.signed_height(pts[i])) <= config.inlier_m ? 1u : 0u;
      }
      if (count > best_count) {
        best_count = count;
        best = h;
      }
    }
    if (best_count < min_inliers) break;

    // Least-squares refinement on the inliers, then the inliers of the refined plane.
    collect_inliers(pts, remaining, best, config.inlier_m, best_inliers);
    for (int r = 0; r < config.refine_rounds; ++r) {
      const auto f = fit_plane(pts, best_inliers);
      if (!f) break;
      collect_inliers(pts, remaining, f->plane, config.inlier_m, inliers);
      if (inliers.size() < 3) break;
      best_inliers.swap(inliers);
    }
    // The plane and centroid reported: fitted to the final inliers.
    const std::optional<Fit> fit =
        config.refine_rounds > 0 ? fit_plane(pts, best_inliers) : std::nullopt;
    if (best_inliers.size() < min_inliers) break;

    PlaneCandidate cand;
    if (fit) {
      cand.plane = fit->plane;
      cand.centroid = fit->centroid;
    } else {
      cand.plane = best;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto i : best_inliers) c += pts[i];
      cand.centroid = c / static_cast<double>(best_inliers.size());
    }
    cand.inliers = best_inliers.size();
    cand.camera_height_m = cand.plane.d;
    cand.tilt_deg = tilt_of(cand.plane);
    out.push_back(cand);

    // Remove the inliers (both lists are ascending).
    std::vector<std::size_t> rest;
    rest.reserve(remaining.size() - best_inliers.size());
    std::set_difference(remaining.begin(), remaining.end(), best_inliers.begin(),
                        best_inliers.end(), std::back_inserter(rest));
    remaining.swap(rest);
  }
  std::stable_sort(out.begin(), out.end(), [](const PlaneCandidate& x, const PlaneCandidate& y) {
    return x.inliers > y.inliers;
  });
  return out;
}

std::optional<std::size_t> choose_ground(const std::vector<PlaneCandidate>& planes,
                                         const GroundChoice& choice) {
  const double norm = choice.up_hint.norm();
  if (!std::isfinite(norm) || norm == 0) return std::nullopt;
  const Eigen::Vector3d up = choice.up_hint / norm;
  const double min_cos = std::cos(choice.max_angle_deg * std::numbers::pi / 180.0);
  std::optional<std::size_t> best;
  double lowest = 0;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    if (planes[i].plane.normal.dot(up) < min_cos) continue;
    const double level = planes[i].centroid.dot(up);
    if (!best || level < lowest) {
      best = i;
      lowest = level;
    }
  }
  return best;
}

}  // namespace ptg::detection
