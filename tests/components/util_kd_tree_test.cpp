// The k-d tree against brute force on random clouds (k = 1, 5, 50, radius), with duplicates,
// non-finite points, an empty tree and k > size; and the statistical outlier removal built on it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "components/util/core/kd_tree.hpp"

namespace ptg::geometry {
namespace {

std::vector<Eigen::Vector3f> random_cloud(std::size_t n, std::uint32_t seed, float extent = 2.0F) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<Eigen::Vector3f> cloud(n);
  for (auto& p : cloud) p = {u(rng), u(rng), u(rng)};
  return cloud;
}

std::vector<float> brute_knn_d2(const std::vector<Eigen::Vector3f>& cloud, const Eigen::Vector3f& q,
                                std::size_t k) {
  std::vector<float> d2;
  for (const auto& p : cloud) {
    if (p.allFinite()) d2.push_back((p - q).squaredNorm());
  }
  std::sort(d2.begin(), d2.end());
  d2.resize(std::min(k, d2.size()));
  return d2;
}

void expect_knn_matches_brute_force(const std::vector<Eigen::Vector3f>& cloud, std::size_t k,
                                    std::uint32_t seed) {
  const KdTree tree(cloud);
  std::vector<std::uint32_t> idx;
  std::vector<float> d2;
  const auto queries = random_cloud(200, seed, 2.5F);
  for (const auto& q : queries) {
    tree.knn(q, k, idx, d2);
    const auto expected = brute_knn_d2(cloud, q, k);
    ASSERT_EQ(d2.size(), expected.size());
    ASSERT_EQ(idx.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_FLOAT_EQ(d2[i], expected[i]) << "k " << k << " rank " << i;
      ASSERT_LT(idx[i], cloud.size());
      // The index names a point at the reported distance.
      EXPECT_FLOAT_EQ((cloud[idx[i]] - q).squaredNorm(), d2[i]);
    }
    // No index twice.
    EXPECT_EQ(std::set<std::uint32_t>(idx.begin(), idx.end()).size(), idx.size());
    // Unsorted: the same set.
    std::vector<std::uint32_t> idx2;
    std::vector<float> d2u;
    tree.knn(q, k, idx2, d2u, false);
    std::sort(d2u.begin(), d2u.end());
    ASSERT_EQ(d2u.size(), d2.size());
    for (std::size_t i = 0; i < d2.size(); ++i) EXPECT_FLOAT_EQ(d2u[i], d2[i]);
  }
}

TEST(KdTree, KnnMatchesBruteForceOnRandomClouds) {
  const auto cloud = random_cloud(2000, 1);
  for (std::size_t k : {1U, 5U, 50U}) expect_knn_matches_brute_force(cloud, k, 7 + k);
}

TEST(KdTree, KnnOnAFlatCloudLikeADepthFrame) {
  // Points on a plane (a wall seen by a camera) give zero extent along one axis.
  std::vector<Eigen::Vector3f> wall;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 80; ++x) wall.emplace_back(0.01F * x, 0.01F * y, 3.0F);
  }
  expect_knn_matches_brute_force(wall, 50, 3);
}

TEST(KdTree, NearestMatchesBruteForce) {
  const auto cloud = random_cloud(1000, 2);
  const KdTree tree(cloud);
  for (const auto& q : random_cloud(300, 5, 3.0F)) {
    std::uint32_t i = 0;
    float d2 = 0;
    ASSERT_TRUE(tree.nearest(q, i, d2));
    EXPECT_FLOAT_EQ(d2, brute_knn_d2(cloud, q, 1)[0]);
    EXPECT_FLOAT_EQ((cloud[i] - q).squaredNorm(), d2);
  }
}

TEST(KdTree, RadiusMatchesBruteForce) {
  const auto cloud = random_cloud(3000, 4);
  const KdTree tree(cloud);
  std::vector<std::uint32_t> got;
  std::vector<float> got_d2;
  for (const float r : {0.0F, 0.1F, 0.4F, 1.5F}) {
    for (const auto& q : random_cloud(100, 9, 2.5F)) {
      std::set<std::uint32_t> expected;
      for (std::uint32_t i = 0; i < cloud.size(); ++i) {
        if ((cloud[i] - q).squaredNorm() <= r * r) expected.insert(i);
      }
      tree.radius(q, r, got);
      EXPECT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected);
      EXPECT_EQ(got.size(), expected.size());
      tree.radius(q, r, got, got_d2);
      ASSERT_EQ(got.size(), got_d2.size());
      for (std::size_t j = 0; j < got.size(); ++j) {
        EXPECT_FLOAT_EQ(got_d2[j], (cloud[got[j]] - q).squaredNorm());
      }
    }
  }
  // A query point of the cloud finds itself at radius 0.
  tree.radius(cloud[17], 0.0F, got);
  EXPECT_NE(std::find(got.begin(), got.end(), 17U), got.end());
  // Negative or non-finite radius: nothing.
  tree.radius(cloud[0], -1.0F, got);
  EXPECT_TRUE(got.empty());
  tree.radius(cloud[0], std::numeric_limits<float>::quiet_NaN(), got);
  EXPECT_TRUE(got.empty());
}

TEST(KdTree, DuplicatesAreAllFound) {
  // 500 copies of one point, 500 of another, and some random ones.
  std::vector<Eigen::Vector3f> cloud(500, Eigen::Vector3f(1, 1, 1));
  cloud.insert(cloud.end(), 500, Eigen::Vector3f(-1, 0, 2));
  const auto extra = random_cloud(100, 11);
  cloud.insert(cloud.end(), extra.begin(), extra.end());
  const KdTree tree(cloud);
  EXPECT_EQ(tree.size(), cloud.size());
  std::vector<std::uint32_t> idx;
  std::vector<float> d2;
  tree.knn({1, 1, 1}, 50, idx, d2);
  ASSERT_EQ(idx.size(), 50U);
  for (std::size_t i = 0; i < idx.size(); ++i) {
    EXPECT_LT(idx[i], 500U);
    EXPECT_EQ(d2[i], 0.0F);
  }
  tree.radius({-1, 0, 2}, 0.0F, idx);
  EXPECT_EQ(idx.size(), 500U);
  expect_knn_matches_brute_force(cloud, 5, 13);
}

TEST(KdTree, EmptyTreeAndKBeyondTheSize) {
  const KdTree empty;
  std::vector<std::uint32_t> idx{1, 2, 3};
  std::vector<float> d2{1, 2, 3};
  empty.knn({0, 0, 0}, 5, idx, d2);
  EXPECT_TRUE(idx.empty());
  EXPECT_TRUE(d2.empty());
  empty.radius({0, 0, 0}, 10.0F, idx);
  EXPECT_TRUE(idx.empty());
  std::uint32_t i = 99;
  float d = -1;
  EXPECT_FALSE(empty.nearest({0, 0, 0}, i, d));
  EXPECT_EQ(i, 99U);

  const KdTree built_empty(std::vector<Eigen::Vector3f>{});
  EXPECT_TRUE(built_empty.empty());

  const auto cloud = random_cloud(7, 3);
  const KdTree small(cloud);
  small.knn({0, 0, 0}, 50, idx, d2);
  ASSERT_EQ(idx.size(), 7U);
  EXPECT_TRUE(std::is_sorted(d2.begin(), d2.end()));
  EXPECT_EQ(std::set<std::uint32_t>(idx.begin(), idx.end()).size(), 7U);
  small.knn({0, 0, 0}, 0, idx, d2);
  EXPECT_TRUE(idx.empty());
}

TEST(KdTree, NonFinitePointsAreLeftOutAndIndicesKeepTheirPlace) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  auto cloud = random_cloud(300, 21);
  for (std::size_t i = 0; i < cloud.size(); i += 7) cloud[i].x() = nan;
  cloud[5].z() = inf;
  const KdTree tree(cloud);
  EXPECT_EQ(tree.size() + tree.skipped(), cloud.size());
  std::vector<std::uint32_t> idx;
  std::vector<float> d2;
  tree.knn({0, 0, 0}, 300, idx, d2);
  EXPECT_EQ(idx.size(), tree.size());
  for (const auto i : idx) EXPECT_TRUE(cloud[i].allFinite());
  expect_knn_matches_brute_force(cloud, 5, 23);
  // A non-finite query answers nothing.
  tree.knn({nan, 0, 0}, 5, idx, d2);
  EXPECT_TRUE(idx.empty());
  // A cloud of nothing but NaN is an empty tree.
  const KdTree none(std::vector<Eigen::Vector3f>(10, Eigen::Vector3f(nan, nan, nan)));
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(none.skipped(), 10U);
}

TEST(KdTree, RebuildReusesTheTree) {
  KdTree tree;
  for (std::uint32_t s = 0; s < 3; ++s) {
    const auto cloud = random_cloud(500 + 100 * s, 30 + s);
    tree.build(cloud);
    EXPECT_EQ(tree.size(), cloud.size());
    std::uint32_t i = 0;
    float d2 = 0;
    ASSERT_TRUE(tree.nearest(cloud[42], i, d2));
    EXPECT_EQ(d2, 0.0F);
  }
}

TEST(StatisticalOutlierRemoval, RemovesIsolatedPointsAndKeepsTheSurface) {
  // A 1 m x 1 m sheet sampled every 1 cm, plus 40 points scattered 0.3 - 1 m off it.
  std::vector<Eigen::Vector3f> cloud;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 100; ++x) cloud.emplace_back(0.01F * x, 0.01F * y, 2.0F);
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  std::uniform_real_distribution<float> off(0.3F, 1.0F);
  for (int i = 0; i < 40; ++i) cloud.emplace_back(u(rng), u(rng), 2.0F - off(rng));
  cloud.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F);

  OutlierRemovalWorkspace ws;
  auto filtered = cloud;
  const std::size_t removed = statistical_outlier_removal(filtered, 50, 1.0, ws);
  EXPECT_EQ(filtered.size() + removed, cloud.size());
  std::size_t outliers_left = 0;
  for (const auto& p : filtered) {
    ASSERT_TRUE(p.allFinite());
    outliers_left += std::abs(p.z() - 2.0F) > 0.1F ? 1 : 0;
  }
  EXPECT_EQ(outliers_left, 0U);
  // alpha = 1 also trims the sheet's own border (fewer neighbours there), but most stays.
  EXPECT_GT(filtered.size(), 8000U);

  // k = 0 or a tiny cloud: untouched.
  auto same = cloud;
  same.pop_back();  // the NaN
  EXPECT_EQ(statistical_outlier_removal(same, 0, 1.0, ws), 0U);
  std::vector<Eigen::Vector3f> two{{0, 0, 0}, {1, 1, 1}};
  EXPECT_EQ(statistical_outlier_removal(two, 50, 1.0, ws), 0U);
  EXPECT_EQ(two.size(), 2U);
}

}  // namespace
}  // namespace ptg::geometry
