#include "components/util/core/voxel_grid.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace ptg::geometry {

namespace {
// 21 bits per axis: +-1 million voxels, 6 km at 6 mm, far beyond any room.
constexpr std::int64_t kAxisBits = 21;
constexpr std::int64_t kAxisOffset = std::int64_t{1} << (kAxisBits - 1);
constexpr std::int64_t kAxisMask = (std::int64_t{1} << kAxisBits) - 1;

std::uint64_t key_of(const Eigen::Vector3f& p, float inverse) {
  const auto axis = [&](float v) {
    return (static_cast<std::int64_t>(std::floor(v * inverse)) + kAxisOffset) & kAxisMask;
  };
  return static_cast<std::uint64_t>(axis(p.x()) | (axis(p.y()) << kAxisBits) |
                                    (axis(p.z()) << (2 * kAxisBits)));
}
}  // namespace

VoxelGridResult voxel_grid(const std::vector<Eigen::Vector3f>& points, float voxel_m) {
  if (!(voxel_m > 0.0F) || !std::isfinite(voxel_m)) {
    throw std::invalid_argument("voxel_grid: voxel size must be a positive number of metres");
  }
  const float inverse = 1.0F / voxel_m;
  VoxelGridResult out;
  std::vector<Eigen::Vector3d> sums;  // double: thousands of points per voxel keep their digits
  std::unordered_map<std::uint64_t, std::uint32_t> slot_of;
  slot_of.reserve(points.size() / 4 + 16);
  for (const auto& p : points) {
    if (!p.allFinite()) {
      ++out.non_finite;
      continue;
    }
    const auto [it, fresh] =
        slot_of.try_emplace(key_of(p, inverse), static_cast<std::uint32_t>(sums.size()));
    if (fresh) {
      sums.emplace_back(Eigen::Vector3d::Zero());
      out.counts.push_back(0);
    }
    sums[it->second] += p.cast<double>();
    ++out.counts[it->second];
  }
  out.points.reserve(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) {
    out.points.emplace_back((sums[i] / out.counts[i]).cast<float>());
  }
  return out;
}

}  // namespace ptg::geometry
