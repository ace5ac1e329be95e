// Statistical outlier removal (Rusu et al. 2008, PCL's StatisticalOutlierRemoval; see
// statistical_outlier_removal in kd_tree.hpp) for points that come from an image grid, as a depth
// camera's pixels do: each point's k nearest neighbours are looked for only among the points whose
// grid cells lie within `radius` cells of its own, in both directions, instead of in the whole
// cloud. Two points near each other in space are near each other in the image, so the window
// holds a point's true neighbours wherever the surface is seen; what it can miss lies behind a
// depth edge or along a surface seen at a grazing angle. A window that holds fewer than k other
// points is widened by 2 cells at a time up to `max_radius`, then the neighbours it has count.
// This is detector.users' outlier removal; tools/bench/users_bench.cpp measures it against the
// k-d tree's and PCL's, for speed and for the points each decides otherwise.
//
// mean distance d_i over the k nearest, mu and sample sigma of the d_i, kept: d_i <= mu + alpha
// sigma, as the k-d tree version. A point with no other point in its widest window is removed and
// left out of mu and sigma.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptg::geometry {

struct OrganisedOutlierWorkspace {
  std::vector<std::int32_t> cell_point;  // per cell of the points' bounding box, -1: empty
  std::vector<float> squared_distances;
  std::vector<float> mean_distance;
};

struct OrganisedOutlierOptions {
  std::size_t k = 50;
  double alpha = 1.0;
  int radius = 6;       // cells: a 13 x 13 window
  int max_radius = 12;  // cells
};

// `points[i]` lies in grid cell `cells[i]` = (column, row); at most one point per cell
// (std::invalid_argument otherwise, and for sizes that differ or radius < 1). Non-finite points
// are removed. Removes the outliers from both vectors, keeping the order; returns how many went.
std::size_t organised_outlier_removal(std::vector<Eigen::Vector3f>& points,
                                      std::vector<std::array<std::int32_t, 2>>& cells,
                                      const OrganisedOutlierOptions& options,
                                      OrganisedOutlierWorkspace& workspace);

}  // namespace ptg::geometry
