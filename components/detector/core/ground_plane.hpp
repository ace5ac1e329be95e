// Plane candidates in a point cloud from a depth camera, given in the camera's optical frame
// (x right, y down, z forward, metres). Used by the ground-based detector (automatic ground), by
// the top-view detector (sensor height and tilt, seed 003 section 2.6) and by a CLI that lists
// the candidate planes so that the user can pick the floor. Plain C++ and Eigen.
//
// Seed 003 fits one plane Z = pX + qY + d with RANSAC and reads the height H = d / sqrt(p^2 + q^2
// + 1) and the zenith angle acos(-n_z) from it (eqs. 2.13-2.16). Here the plane is n . p + d = 0
// with a unit normal (no singularity for planes parallel to the optical axis, such as the floor
// seen by a horizontal camera), found by sequential RANSAC so that a table top or a wall that
// outnumbers the floor does not hide it, and refined by least squares on its inliers.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "components/detector/core/person_detection.hpp"

namespace ptg::detection {

struct PlaneSearchConfig {
  double inlier_m = 0.03;      // a point within this distance of a plane supports it, m
  std::size_t max_planes = 5;  // stop after this many planes
  // Stop when the best plane left has fewer inliers than this fraction of the points searched
  // (the finite points, after subsampling), in (0, 1].
  double min_inlier_fraction = 0.05;
  int iterations = 200;    // RANSAC hypotheses (3-point samples) per plane
  std::uint32_t seed = 1;  // the same seed and input give the same planes
  // Searched points: a uniform random subsample of the finite input points of at most this many
  // (for speed: 20000 points locate a plane to well under a millimetre).
  std::size_t max_points = 20000;
  // Least-squares refinement rounds after RANSAC: fit by PCA to the inliers, take the inliers of
  // the fitted plane, fit again.
  int refine_rounds = 2;

  // Empty when consistent, else a line per problem naming the field.
  std::vector<std::string> problems() const;
};

struct PlaneCandidate {
  // Unit normal oriented so that the camera origin lies on its positive side: plane.d > 0 and
  // plane.signed_height(0) = plane.d is the camera's distance (height) above the plane.
  GroundPlane plane;
  std::size_t inliers = 0;  // among the points searched (after subsampling), not the input
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the inliers, camera frame, m
  double camera_height_m = 0.0;                        // = plane.d
  // Angle between the optical axis z and the direction from the camera towards the plane
  // (-normal), degrees: 0 for a camera looking straight down at the floor, 90 for a camera whose
  // optical axis is parallel to the plane (a horizontal camera, for the floor). Seed 003 eq. 2.15.
  double tilt_deg = 0.0;
};

// Sequential RANSAC: finds the plane with the most inliers, refines it, removes its inliers and
// searches again, until max_planes or too few inliers. Non-finite points are skipped.
// Deterministic for a given seed (mt19937, drawn without library distributions). Largest first.
// Throws std::invalid_argument when config.problems() is not empty.
std::vector<PlaneCandidate> find_planes(const std::vector<Eigen::Vector3f>& points,
                                        const PlaneSearchConfig& config);

struct GroundChoice {
  // The direction "up" in the camera frame, roughly: -y for an upright camera, -z for a camera on
  // the ceiling looking down. Need not be unit length; must not be zero.
  Eigen::Vector3d up_hint = -Eigen::Vector3d::UnitY();
  double max_angle_deg = 45;  // a plane's normal must lie within this angle of up_hint
};

// The floor among the candidates: of the planes whose normal lies within max_angle_deg of
// up_hint, the one whose centroid is lowest along up_hint (the floor, not a table top).
// nullopt when no plane qualifies (or up_hint is zero or not finite).
std::optional<std::size_t> choose_ground(const std::vector<PlaneCandidate>& planes,
                                         const GroundChoice& choice);

// The same candidate quantities for a given plane (e.g. one read from a calibration file):
// orients the normal towards the camera and fills camera_height_m and tilt_deg.
PlaneCandidate describe_plane(const GroundPlane& plane);

}  // namespace ptg::detection
