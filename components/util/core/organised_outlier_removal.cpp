#include "components/util/core/organised_outlier_removal.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ptg::geometry {

namespace {

// The sum of the square roots of the `count` smallest of d2[0, m) (non-negative, count <= m).
// The count-th smallest is found by bisection on the bit patterns, which order as the values do
// for non-negative floats; every step is a branch-free count that the compiler vectorises, where
// std::nth_element's comparisons mispredict about half the time on distances. The bisection
// stops within 2^10 units in the last place (a relative 1.2e-4): the values between then count
// as the bracket's middle, which moves the sum by less than 1e-4 of a distance each.
double sum_of_smallest_roots(const float* d2, std::size_t m, std::size_t count) {
  float largest = 0.0F;
  for (std::size_t q = 0; q < m; ++q) largest = std::max(largest, d2[q]);
  std::uint32_t lo = 0;
  auto hi = std::bit_cast<std::uint32_t>(largest);
  while (hi - lo > 1024) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    const float t = std::bit_cast<float>(mid);
    std::size_t at_most = 0;
    for (std::size_t q = 0; q < m; ++q) at_most += d2[q] <= t ? 1 : 0;
    if (at_most >= count) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  // Below lo: fewer than count; up to hi: at least count.
  const float floor_value = std::bit_cast<float>(lo);
  const float kth = std::bit_cast<float>(lo + (hi - lo) / 2);
  float below = 0.0F;
  std::size_t n_below = 0;
  for (std::size_t q = 0; q < m; ++q) {
    const bool in = d2[q] < floor_value;
    below += in ? std::sqrt(d2[q]) : 0.0F;
    n_below += in ? 1 : 0;
  }
  return static_cast<double>(below) +
         static_cast<double>(count - n_below) * std::sqrt(static_cast<double>(kth));
}

// Keeps the points (and their cells) for which keep(i) holds, in their order.
template <class Keep>
void keep_only(std::vector<Eigen::Vector3f>& points,
               std::vector<std::array<std::int32_t, 2>>& cells, Keep keep) {
  std::size_t to = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!keep(i)) continue;
    points[to] = points[i];
    cells[to++] = cells[i];
  }
  points.resize(to);
  cells.resize(to);
}

}  // namespace

std::size_t organised_outlier_removal(std::vector<Eigen::Vector3f>& points,
                                      std::vector<std::array<std::int32_t, 2>>& cells,
                                      const OrganisedOutlierOptions& options,
                                      OrganisedOutlierWorkspace& ws) {
  if (points.size() != cells.size()) {
    throw std::invalid_argument("organised_outlier_removal: one grid cell per point expected");
  }
  if (options.radius < 1 || options.max_radius < options.radius) {
    throw std::invalid_argument("organised_outlier_removal: need 1 <= radius <= max_radius");
  }
  const std::size_t before = points.size();
  keep_only(points, cells, [&](std::size_t i) { return points[i].allFinite(); });
  const std::size_t n = points.size();
  if (options.k == 0 || n < 3 || !std::isfinite(options.alpha)) return before - n;

  std::array<std::int32_t, 2> lo = cells.front();
  std::array<std::int32_t, 2> hi = cells.front();
  for (const auto& c : cells) {
    lo = {std::min(lo[0], c[0]), std::min(lo[1], c[1])};
    hi = {std::max(hi[0], c[0]), std::max(hi[1], c[1])};
  }
  const std::int64_t width = std::int64_t{hi[0]} - lo[0] + 1;
  const std::int64_t height = std::int64_t{hi[1]} - lo[1] + 1;
  if (width * height > (std::int64_t{1} << 28)) {
    throw std::invalid_argument("organised_outlier_removal: the cells span more than 2^28");
  }
  ws.cell_point.assign(static_cast<std::size_t>(width * height), -1);
  const auto at = [&](std::int64_t col, std::int64_t row) -> std::int32_t& {
    return ws.cell_point[static_cast<std::size_t>((row - lo[1]) * width + (col - lo[0]))];
  };
  for (std::size_t i = 0; i < n; ++i) {
    auto& slot = at(cells[i][0], cells[i][1]);
    if (slot >= 0) {
      throw std::invalid_argument("organised_outlier_removal: two points in one grid cell");
    }
    slot = static_cast<std::int32_t>(i);
  }

  const std::size_t k = options.k;
  ws.mean_distance.resize(n);
  const int widest = options.max_radius;
  ws.squared_distances.resize(static_cast<std::size_t>(2 * widest + 1) * (2 * widest + 1));
  float* d2 = ws.squared_distances.data();
  const std::int32_t* grid = ws.cell_point.data();
  // Every point of the window around (col, row), the point itself included (at distance 0):
  // their squared distances into d2; returns how many.
  const auto window = [&](const Eigen::Vector3f& p, std::int64_t col, std::int64_t row, int r) {
    std::size_t m = 0;
    const std::int64_t x0 = std::max<std::int64_t>(col - r, lo[0]) - lo[0];
    const std::int64_t x1 = std::min<std::int64_t>(col + r, hi[0]) - lo[0];
    const std::int64_t y0 = std::max<std::int64_t>(row - r, lo[1]) - lo[1];
    const std::int64_t y1 = std::min<std::int64_t>(row + r, hi[1]) - lo[1];
    for (std::int64_t y = y0; y <= y1; ++y) {
      const std::int32_t* cells_of_row = grid + y * width;
      for (std::int64_t x = x0; x <= x1; ++x) {
        const std::int32_t j = cells_of_row[x];
        if (j >= 0) d2[m++] = (points[static_cast<std::size_t>(j)] - p).squaredNorm();
      }
    }
    return m;
  };
  double sum = 0.0;
  double sum_sq = 0.0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = points[i];
    // The first `radius`, then 2 more cells at a time while the window holds fewer than k others.
    int r = options.radius;
    std::size_t m = window(p, cells[i][0], cells[i][1], r);
    while (m < k + 1 && r < widest) {
      r = std::min(r + 2, widest);
      m = window(p, cells[i][0], cells[i][1], r);
    }
    if (m < 2) {
      ws.mean_distance[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    // The kk + 1 nearest include the point itself, which adds 0 to the sum.
    const std::size_t kk = std::min(k, m - 1);
    const double mean = sum_of_smallest_roots(d2, m, kk + 1) / static_cast<double>(kk);
    ws.mean_distance[i] = static_cast<float>(mean);
    sum += mean;
    sum_sq += mean * mean;
    ++counted;
  }
  // With fewer than two mean distances there is nothing to compare: only the points without
  // neighbours go (their mean distance is infinite).
  const double mu = counted > 0 ? sum / static_cast<double>(counted) : 0.0;
  const double variance =
      counted < 2 ? 0.0 : std::max(0.0, (sum_sq - sum * mu) / static_cast<double>(counted - 1));
  const double limit =
      counted < 2 ? std::numeric_limits<double>::max() : mu + options.alpha * std::sqrt(variance);
  keep_only(points, cells, [&](std::size_t i) { return ws.mean_distance[i] <= limit; });
  return before - points.size();
}

}  // namespace ptg::geometry
