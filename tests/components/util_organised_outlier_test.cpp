// The outlier removal on an image grid against the k-d tree's exact one (PCL's method) on
// organised clouds made here: a noisy surface seen from the front, flying points behind a depth
// edge, a sparse grid the window must widen for, and the refusals.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "components/util/core/kd_tree.hpp"
#include "components/util/core/organised_outlier_removal.hpp"

namespace ptg::geometry {
namespace {

using Cells = std::vector<std::array<std::int32_t, 2>>;

float pixel(int offset) {
  return static_cast<float>(offset);
}

// A surface 2 m away seen by a camera of focal length 525 px, sampled every `every` pixels,
// 2 mm depth noise; each point's cell is its sample position.
void sheet(std::vector<Eigen::Vector3f>& points, Cells& cells, int cols, int rows, int every,
           std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0F, 0.002F);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const float z = 2.0F + noise(rng);
      points.emplace_back(pixel(c * every - 160) * z / 525.0F, pixel(r * every - 120) * z / 525.0F,
                          z);
      cells.push_back({c, r});
    }
  }
}

TEST(OrganisedOutlierRemoval, DecidesLikeTheKdTreeOnASurfaceSeenFromTheFront) {
  std::vector<Eigen::Vector3f> points;
  Cells cells;
  sheet(points, cells, 40, 60, 5, 3);
  // Flying points: cells along the sheet's right edge and beyond it, depths stepping away.
  for (int r = 0; r < 60; r += 3) {
    for (int s = 1; s <= 3; ++s) {
      const float z = 2.0F + 0.25F * pixel(s);
      points.emplace_back(pixel((39 + s) * 5 - 160) * z / 525.0F, pixel(r * 5 - 120) * z / 525.0F,
                          z);
      cells.push_back({39 + s, r});
    }
  }
  auto exact = points;
  OutlierRemovalWorkspace tree_ws;
  const auto removed_exact = statistical_outlier_removal(exact, 50, 1.0, tree_ws);
  auto kept = points;
  auto kept_cells = cells;
  OrganisedOutlierWorkspace ws;
  const auto removed = organised_outlier_removal(kept, kept_cells, {}, ws);
  ASSERT_EQ(kept.size(), kept_cells.size());
  EXPECT_EQ(kept.size() + removed, points.size());
  // Every flying point goes, as with the exact method.
  for (const auto& p : kept) EXPECT_LT(p.z(), 2.1F);
  for (const auto& p : exact) EXPECT_LT(p.z(), 2.1F);
  // The decisions differ for at most 1% of the points.
  std::size_t apart = 0;
  std::size_t a = 0;
  std::size_t b = 0;
  for (const auto& p : points) {
    const bool in_window = a < kept.size() && kept[a] == p;
    const bool in_exact = b < exact.size() && exact[b] == p;
    a += in_window ? 1 : 0;
    b += in_exact ? 1 : 0;
    apart += in_window != in_exact ? 1 : 0;
  }
  EXPECT_LE(apart, points.size() / 100) << removed << " removed, exactly " << removed_exact;
  // The kept cells are the kept points' own.
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto at = std::find(points.begin(), points.end(), kept[i]) - points.begin();
    EXPECT_EQ(kept_cells[i], cells[static_cast<std::size_t>(at)]);
  }
}

// Four points 0.8 m in front of a surface, in the middle of a hole of it 15 cells wide: their
// 13 x 13 windows hold only each other, so without widening they look like a dense patch and
// stay; the window widens to 25 x 25, reaches the surface, and they go, as the exact method
// has them go.
TEST(OrganisedOutlierRemoval, ASparseWindowWidensUntilItHoldsTheNeighbours) {
  std::vector<Eigen::Vector3f> surface;
  Cells surface_cells;
  sheet(surface, surface_cells, 60, 60, 1, 8);
  std::vector<Eigen::Vector3f> points;
  Cells cells;
  for (std::size_t i = 0; i < surface.size(); ++i) {
    if (std::abs(surface_cells[i][0] - 30) > 7 || std::abs(surface_cells[i][1] - 30) > 7) {
      points.push_back(surface[i]);
      cells.push_back(surface_cells[i]);
    }
  }
  for (const int c : {29, 30}) {
    for (const int r : {29, 30}) {
      points.emplace_back(pixel(c - 160) * 1.2F / 525.0F, pixel(r - 120) * 1.2F / 525.0F, 1.2F);
      cells.push_back({c, r});
    }
  }
  const auto in_front = [](const std::vector<Eigen::Vector3f>& kept) {
    return std::count_if(kept.begin(), kept.end(), [](const auto& p) { return p.z() < 1.5F; });
  };
  auto exact = points;
  OutlierRemovalWorkspace tree_ws;
  statistical_outlier_removal(exact, 50, 1.0, tree_ws);
  EXPECT_EQ(in_front(exact), 0);
  OrganisedOutlierWorkspace ws;
  auto kept = points;
  auto kept_cells = cells;
  organised_outlier_removal(kept, kept_cells, {}, ws);
  EXPECT_EQ(in_front(kept), 0);
  auto narrow = points;
  auto narrow_cells = cells;
  organised_outlier_removal(narrow, narrow_cells, {.radius = 6, .max_radius = 6}, ws);
  EXPECT_EQ(in_front(narrow), 4);
}

TEST(OrganisedOutlierRemoval, NonFiniteLonelyAndTinyInputs) {
  std::vector<Eigen::Vector3f> points;
  Cells cells;
  sheet(points, cells, 20, 20, 5, 4);
  points.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0F, 2.0F);
  cells.push_back({30, 30});
  points.emplace_back(0.0F, 0.0F, 2.0F);  // alone: no other point within 12 cells
  cells.push_back({60, 60});
  OrganisedOutlierWorkspace ws;
  auto kept = points;
  auto kept_cells = cells;
  const auto removed = organised_outlier_removal(kept, kept_cells, {}, ws);
  EXPECT_GE(removed, 2U);
  for (const auto& c : kept_cells) EXPECT_LT(c[0], 30);
  // k = 0 removes only what is not finite; two points are left as they are.
  auto same = points;
  auto same_cells = cells;
  EXPECT_EQ(organised_outlier_removal(same, same_cells, {.k = 0}, ws), 1U);
  std::vector<Eigen::Vector3f> two{{0, 0, 1}, {5, 5, 5}};
  Cells two_cells{{0, 0}, {1, 0}};
  EXPECT_EQ(organised_outlier_removal(two, two_cells, {}, ws), 0U);
}

TEST(OrganisedOutlierRemoval, RefusesCellsThatDoNotFitThePoints) {
  std::vector<Eigen::Vector3f> points{{0, 0, 1}, {0.01F, 0, 1}, {0.02F, 0, 1}};
  Cells cells{{0, 0}, {1, 0}};
  OrganisedOutlierWorkspace ws;
  EXPECT_THROW(organised_outlier_removal(points, cells, {}, ws), std::invalid_argument);
  cells = {{0, 0}, {1, 0}, {1, 0}};
  EXPECT_THROW(organised_outlier_removal(points, cells, {}, ws), std::invalid_argument);
  cells = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_THROW(organised_outlier_removal(points, cells, {.radius = 0}, ws), std::invalid_argument);
  EXPECT_THROW(organised_outlier_removal(points, cells, {.radius = 4, .max_radius = 3}, ws),
               std::invalid_argument);
}

}  // namespace
}  // namespace ptg::geometry
