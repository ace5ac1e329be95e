// fusion.users' core: cross-camera correspondence at 0.4 m, concatenation and the 5 mm voxel
// grid, stable ids, stale cameras, people close together in one camera.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <tuple>

#include "components/fusion/core/user_fusion.hpp"

namespace ptg::fusion {
namespace {

constexpr std::int64_t kMs = 1'000'000;

double pi() {
  return std::acos(-1.0);
}

// A person's visible surface as a camera at `view_angle` (radians, around z) sees it: the half of
// a vertical cylinder of radius 0.15 m facing the camera, 1.7 m tall, `n` random points.
CameraUser user_at(double x, double y, double view_angle, std::mt19937& rng, int n = 3000) {
  std::uniform_real_distribution<double> along(-pi() / 2, pi() / 2);
  std::uniform_real_distribution<double> up(0.0, 1.7);
  CameraUser u;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const double a = view_angle + along(rng);
    const Eigen::Vector3f p(static_cast<float>(x + 0.15 * std::cos(a)),
                            static_cast<float>(y + 0.15 * std::sin(a)),
                            static_cast<float>(up(rng)));
    u.cloud.push_back(p);
    sum += p.head<2>().cast<double>();
  }
  const Eigen::Vector2d c = sum / n;
  u.floor_centroid = Eigen::Vector3d(c.x(), c.y(), 0.0);
  return u;
}

CameraUsers camera(const std::string& name, std::int64_t stamp, std::vector<CameraUser> users) {
  CameraUsers c;
  c.camera = name;
  c.stamp_ns = stamp;
  c.users = std::move(users);
  return c;
}

// The nearest fused person to (x, y), or nullptr.
const FusedPerson* near(const std::vector<FusedPerson>& persons, double x, double y) {
  const FusedPerson* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& p : persons) {
    const double d = (p.floor_centroid.head<2>() - Eigen::Vector2d(x, y)).norm();
    if (d < best_d) {
      best_d = d;
      best = &p;
    }
  }
  return best;
}

TEST(FusionConfigTest, DefaultsAreConsistentAndBadFieldsAreNamed) {
  EXPECT_TRUE(FusionConfig{}.problems().empty());
  FusionConfig c;
  c.correspondence_m = 0;
  c.voxel_m = std::numeric_limits<double>::quiet_NaN();
  c.max_age_s = -1;
  EXPECT_EQ(c.problems().size(), 3U);
  EXPECT_THROW(UserFusion{c}, std::invalid_argument);
}

TEST(UserFusionTest, TwoCamerasSeeingTheSameTwoPeopleGiveTwoPersons) {
  std::mt19937 rng(1);
  UserFusion fusion(FusionConfig{});
  // Camera A looks from -y, camera B from +x; B's registration is off by 10 cm.
  const auto a1 = user_at(0.0, 0.0, -pi() / 2, rng), a2 = user_at(1.5, 0.5, -pi() / 2, rng);
  const auto b1 = user_at(0.07, 0.07, 0.0, rng), b2 = user_at(1.57, 0.57, 0.0, rng);
  fusion.add(camera("A", 0, {a1, a2}));
  fusion.add(camera("B", 10 * kMs, {b2, b1}));
  const auto persons = fusion.fuse(20 * kMs);
  ASSERT_EQ(persons.size(), 2U);
  const float voxel = static_cast<float>(FusionConfig{}.voxel_m);
  for (const auto& p : persons) {
    EXPECT_EQ(p.cameras, (std::vector<std::string>{"A", "B"}));
    EXPECT_EQ(p.stamp_ns, 10 * kMs);
    // Concatenated and downsampled: no more points than both clouds, at most one per voxel.
    EXPECT_LE(p.cloud.size(), a1.cloud.size() + b1.cloud.size());
    EXPECT_GT(p.cloud.size(), a1.cloud.size());
    std::set<std::tuple<long, long, long>> cells;
    for (const auto& q : p.cloud) {
      cells.insert({std::lround(std::floor(q.x() / voxel)), std::lround(std::floor(q.y() / voxel)),
                    std::lround(std::floor(q.z() / voxel))});
    }
    EXPECT_EQ(cells.size(), p.cloud.size());
    EXPECT_EQ(p.floor_centroid.z(), 0.0);
  }
  const FusedPerson* first = near(persons, 0.0, 0.0);
  const FusedPerson* second = near(persons, 1.5, 0.5);
  ASSERT_NE(first, second);
  EXPECT_LT(first->floor_centroid.head<2>().norm(), 0.15);
  EXPECT_LT((second->floor_centroid.head<2>() - Eigen::Vector2d(1.5, 0.5)).norm(), 0.15);
  EXPECT_NEAR(first->centroid.z(), 0.85, 0.05);
  EXPECT_NE(first->id, second->id);
  EXPECT_EQ(fusion.stats().merged_users, 2U);
}

TEST(UserFusionTest, IdsAreStableWhilePeopleWalkAndANewPersonGetsANewId) {
  std::mt19937 rng(2);
  UserFusion fusion(FusionConfig{});
  std::uint32_t id1 = 0, id2 = 0;
  for (int f = 0; f < 30; ++f) {
    const std::int64_t t = f * 100 * kMs;  // 10 Hz, people at 1 m/s: 0.1 m per call
    const double x1 = -1.0 + 0.1 * f, x2 = 1.0 - 0.05 * f;
    std::vector<CameraUser> a{user_at(x1, 0.0, -pi() / 2, rng, 500),
                              user_at(x2, 1.0, -pi() / 2, rng, 500)};
    std::vector<CameraUser> b{user_at(x2 + 0.05, 1.05, 0.0, rng, 500),
                              user_at(x1 + 0.05, 0.05, 0.0, rng, 500)};
    fusion.add(camera("A", t, a));
    fusion.add(camera("B", t + 5 * kMs, b));
    if (f == 20) fusion.add(camera("C", t, {user_at(-1.5, 2.5, pi(), rng, 500)}));
    const auto persons = fusion.fuse(t + 10 * kMs);
    ASSERT_GE(persons.size(), 2U) << f;
    const FusedPerson* p1 = near(persons, x1, 0.0);
    const FusedPerson* p2 = near(persons, x2, 1.0);
    if (f == 0) {
      id1 = p1->id;
      id2 = p2->id;
      EXPECT_NE(id1, id2);
    }
    EXPECT_EQ(p1->id, id1) << f;
    EXPECT_EQ(p2->id, id2) << f;
    if (f >= 20 && f < 25) {  // camera C's person, alone, until C goes stale
      ASSERT_EQ(persons.size(), 3U) << f;
      const FusedPerson* p3 = near(persons, -1.5, 2.5);
      EXPECT_NE(p3->id, id1);
      EXPECT_NE(p3->id, id2);
      EXPECT_EQ(p3->cameras, std::vector<std::string>{"C"});
    }
  }
  EXPECT_EQ(fusion.stats().ids_created, 3U);
}

TEST(UserFusionTest, APersonSeenByOneCameraOnlyIsStillAPerson) {
  std::mt19937 rng(3);
  UserFusion fusion(FusionConfig{});
  fusion.add(camera("A", 0, {user_at(0, 0, -pi() / 2, rng), user_at(2, 0, -pi() / 2, rng)}));
  fusion.add(camera(
      "B", 0, {user_at(0.1, 0, 0, rng), user_at(2.05, 0.05, 0, rng), user_at(1.0, 2.0, 0, rng)}));
  const auto persons = fusion.fuse(0);
  ASSERT_EQ(persons.size(), 3U);
  const FusedPerson* third = near(persons, 1.0, 2.0);
  EXPECT_EQ(third->cameras, std::vector<std::string>{"B"});
  // One camera's cloud through the voxel grid alone.
  EXPECT_LE(third->cloud.size(), 3000U);
  EXPECT_EQ(near(persons, 0, 0)->cameras.size(), 2U);
}

TEST(UserFusionTest, AStaleCameraIsLeftOutAndCounted) {
  std::mt19937 rng(4);
  FusionConfig config;
  config.max_age_s = 0.5;
  UserFusion fusion(config);
  fusion.add(camera("A", 0, {user_at(0, 0, -pi() / 2, rng)}));
  fusion.add(camera("B", 0, {user_at(0.05, 0, 0, rng), user_at(3, 3, 0, rng)}));
  EXPECT_EQ(fusion.fuse(100 * kMs).size(), 2U);
  // B's host vanishes; A keeps sending. B's lone person must not stay frozen at (3, 3).
  fusion.add(camera("A", 600 * kMs, {user_at(0.1, 0, -pi() / 2, rng)}));
  const auto persons = fusion.fuse(700 * kMs);
  ASSERT_EQ(persons.size(), 1U);
  EXPECT_EQ(persons[0].cameras, std::vector<std::string>{"A"});
  EXPECT_EQ(fusion.stats().stale_cameras, 1U);
  // Everybody stale: nobody.
  EXPECT_TRUE(fusion.fuse(5000 * kMs).empty());
  EXPECT_EQ(fusion.stats().stale_cameras, 3U);
}

TEST(UserFusionTest, PeopleThirtyCentimetresApartInOneCameraStayTwo) {
  std::mt19937 rng(5);
  UserFusion fusion(FusionConfig{});
  // Within the 0.4 m gate of each other, but one camera saw two users: two people.
  fusion.add(camera("A", 0, {user_at(0, 0, -pi() / 2, rng), user_at(0.3, 0, -pi() / 2, rng)}));
  auto persons = fusion.fuse(0);
  EXPECT_EQ(persons.size(), 2U);
  // A second camera sees the same two, 5 cm off: each pairs with its nearest, still two.
  fusion.add(camera("B", 0, {user_at(0.35, 0.03, 0, rng), user_at(0.05, 0.03, 0, rng)}));
  persons = fusion.fuse(0);
  ASSERT_EQ(persons.size(), 2U);
  for (const auto& p : persons) EXPECT_EQ(p.cameras.size(), 2U);
  const FusedPerson* left = near(persons, 0, 0);
  const FusedPerson* right = near(persons, 0.3, 0);
  EXPECT_NE(left, right);
  EXPECT_LT(left->floor_centroid.x(), right->floor_centroid.x());
}

TEST(UserFusionTest, ChainsOfUsersDoNotPullDistantPeopleTogether) {
  std::mt19937 rng(6);
  UserFusion fusion(FusionConfig{});
  // A - B and B - C are within 0.4 m, A - C is not: complete linkage gives two persons.
  fusion.add(camera("A", 0, {user_at(0.0, 0, 0, rng, 300)}));
  fusion.add(camera("B", 0, {user_at(0.35, 0, 0, rng, 300)}));
  fusion.add(camera("C", 0, {user_at(0.72, 0, 0, rng, 300)}));
  EXPECT_EQ(fusion.fuse(0).size(), 2U);
}

TEST(UserFusionTest, OutOfOrderAndInvalidInputIsCounted) {
  std::mt19937 rng(7);
  UserFusion fusion(FusionConfig{});
  fusion.add(camera("A", 100 * kMs, {user_at(0, 0, 0, rng, 100)}));
  fusion.add(camera("A", 50 * kMs, {user_at(2, 2, 0, rng, 100)}));  // older: ignored
  EXPECT_EQ(fusion.stats().out_of_order, 1U);
  CameraUser bad = user_at(1, 1, 0, rng, 10);
  bad.floor_centroid.x() = std::numeric_limits<double>::quiet_NaN();
  CameraUser empty_cloud;
  empty_cloud.floor_centroid = Eigen::Vector3d(-2, 0, 0);
  fusion.add(camera("B", 100 * kMs, {bad, empty_cloud}));
  EXPECT_EQ(fusion.stats().invalid_users, 1U);
  const auto persons = fusion.fuse(120 * kMs);
  ASSERT_EQ(persons.size(), 2U);
  // A user with no points keeps its floor centroid.
  const FusedPerson* e = near(persons, -2, 0);
  EXPECT_TRUE(e->cloud.empty());
  EXPECT_NEAR(e->floor_centroid.x(), -2.0, 1e-12);
  EXPECT_LT(near(persons, 0, 0)->floor_centroid.head<2>().norm(), 0.15);
}

}  // namespace
}  // namespace ptg::fusion
