// Voxel-grid downsampling: the points of each occupied cube of side `voxel_m` replaced by their
// centroid (as PCL's VoxelGrid does), in one pass over a hash of voxel keys. Points with a
// non-finite coordinate are skipped and counted.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptg::geometry {

struct VoxelGridResult {
  std::vector<Eigen::Vector3f> points;  // one centroid per occupied voxel
  std::vector<std::uint32_t> counts;    // points that fell in each voxel
  std::size_t non_finite = 0;           // input points skipped
};

// Throws std::invalid_argument when voxel_m is not a positive finite number. The order of the
// output is deterministic (by first occurrence in the input).
VoxelGridResult voxel_grid(const std::vector<Eigen::Vector3f>& points, float voxel_m);

}  // namespace ptg::geometry
