// Plane candidates (sequential RANSAC + least squares) and the choice of the floor among them, on
// depth images ray-cast here from a floor, a table and a wall seen by a camera 2.5 m high.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "components/detector/core/ground_plane.hpp"

namespace ptg::detection {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A camera at (0, 0, height) in a world with z up and the floor at z = 0, looking down at `tilt`
// degrees from the vertical, towards +y: columns of r are the camera's x, y, z axes in the world.
struct Camera {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
};

Camera camera(double height, double tilt_deg) {
  const double s = std::sin(tilt_deg * kDeg), c = std::cos(tilt_deg * kDeg);
  const Eigen::Vector3d z(0, s, -c), x(1, 0, 0);
  Camera cam;
  cam.r.col(0) = x;
  cam.r.col(1) = z.cross(x);
  cam.r.col(2) = z;
  cam.t = Eigen::Vector3d(0, 0, height);
  return cam;
}

struct Table {
  Eigen::Vector2d min, max;
  double top;
};

// Ray-casts a 160 x 120 depth image (Kinect-like 58.5 deg horizontal field of view) of the floor,
// one table top and the wall x = wall_x, with Gaussian depth noise and a fraction of NaN pixels,
// and returns the points in the camera frame.
std::vector<Eigen::Vector3f> cloud(const Camera& cam, const Table& table, double wall_x,
                                   double noise_m, double nan_fraction, std::uint32_t seed) {
  const int w = 160, h = 120;
  const double f = (w / 2.0) / std::tan(58.5 / 2 * kDeg);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, noise_m);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<Eigen::Vector3f> out;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray_c((u - (w - 1) / 2.0) / f, (v - (h - 1) / 2.0) / f, 1.0);
      const Eigen::Vector3d d = cam.r * ray_c;  // world direction; the parameter s is depth z
      double s = std::numeric_limits<double>::infinity();
      if (d.z() < 0) s = -cam.t.z() / d.z();  // floor
      if (d.z() < 0) {
        const double st = (table.top - cam.t.z()) / d.z();
        const Eigen::Vector3d p = cam.t + st * d;
        if (st > 0 && p.x() >= table.min.x() && p.x() <= table.max.x() && p.y() >= table.min.y() &&
            p.y() <= table.max.y()) {
          s = std::min(s, st);
        }
      }
      if (d.x() > 0) {
        const double sw = (wall_x - cam.t.x()) / d.x();
        if (sw > 0) s = std::min(s, sw);
      }
      if (!std::isfinite(s) || s > 8) continue;
      const double z = s + gauss(rng);
      if (uniform(rng) < nan_fraction) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        out.emplace_back(nan, nan, nan);
      } else {
        out.push_back((z * ray_c).cast<float>());
      }
    }
  }
  return out;
}

// The expected plane, in the camera frame, of the world plane n_w . p + d_w = 0.
GroundPlane in_camera(const Camera& cam, const Eigen::Vector3d& n_w, double d_w) {
  // n_w . (R p_c + t) + d_w = (R^T n_w) . p_c + (n_w . t + d_w)
  GroundPlane g{cam.r.transpose() * n_w, n_w.dot(cam.t) + d_w};
  if (g.d < 0) g = {-g.normal, -g.d};
  return g;
}

int find(const std::vector<PlaneCandidate>& planes, const GroundPlane& want) {
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const double angle = std::acos(std::clamp(planes[i].plane.normal.dot(want.normal), -1.0, 1.0));
    if (angle < 2 * kDeg && std::abs(planes[i].plane.d - want.d) < 0.03) return static_cast<int>(i);
  }
  return -1;
}

class FloorTableWall : public ::testing::TestWithParam<double> {};

TEST_P(FloorTableWall, FindsAllThreeAndChoosesTheFloor) {
  const double tilt = GetParam();
  const Camera cam = camera(2.5, tilt);
  // The table and the wall where the camera sees them: below it when it looks straight down,
  // ahead (+y) when it is tilted.
  const double ahead = 2.5 * std::tan(tilt * kDeg);
  const Table table{{-0.7, ahead - 0.4}, {0.2, ahead + 0.4}, 0.8};
  const double wall_x = 0.9;
  const auto points = cloud(cam, table, wall_x, 0.004, 0.05, 7);

  const auto planes = find_planes(points, PlaneSearchConfig{});
  ASSERT_GE(planes.size(), 3u);
  for (std::size_t i = 1; i < planes.size(); ++i) {
    EXPECT_GE(planes[i - 1].inliers, planes[i].inliers) << "largest first";
  }
  for (const auto& p : planes) {
    EXPECT_NEAR(p.plane.normal.norm(), 1.0, 1e-9);
    EXPECT_GT(p.plane.d, 0) << "the camera on the positive side";
    EXPECT_DOUBLE_EQ(p.camera_height_m, p.plane.d);
  }
  const GroundPlane floor = in_camera(cam, Eigen::Vector3d::UnitZ(), 0);
  const int f = find(planes, floor);
  const int t = find(planes, in_camera(cam, Eigen::Vector3d::UnitZ(), -0.8));
  const int w = find(planes, in_camera(cam, -Eigen::Vector3d::UnitX(), wall_x));
  ASSERT_GE(f, 0) << "floor";
  EXPECT_GE(t, 0) << "table";
  EXPECT_GE(w, 0) << "wall";

  // A camera looking down: up is roughly -z in its frame.
  const auto chosen = choose_ground(planes, GroundChoice{-Eigen::Vector3d::UnitZ(), 45});
  ASSERT_TRUE(chosen.has_value());
  EXPECT_EQ(static_cast<int>(*chosen), f) << "the floor, not the table top";
  const PlaneCandidate& g = planes[*chosen];
  EXPECT_NEAR(g.camera_height_m, 2.5, 0.01);
  EXPECT_NEAR(g.tilt_deg, tilt, 0.5);
  EXPECT_NEAR(std::acos(std::clamp(g.plane.normal.dot(floor.normal), -1.0, 1.0)) / kDeg, 0, 0.5);
  EXPECT_NEAR(floor.signed_height(g.centroid), 0, 0.01) << "the centroid lies on the floor";
}

INSTANTIATE_TEST_SUITE_P(Tilts, FloorTableWall, ::testing::Values(0.0, 35.0));

TEST(GroundPlane, AnUprightCameraUsesTheDefaultHint) {
  // Nearly horizontal (80 deg from looking down): up is about -y in the camera frame.
  const Camera cam = camera(2.5, 80);
  const Table table{{-0.6, 3.0}, {0.3, 3.8}, 0.8};
  const auto planes = find_planes(cloud(cam, table, 1.5, 0.004, 0.02, 3), PlaneSearchConfig{});
  const auto chosen = choose_ground(planes, GroundChoice{});
  ASSERT_TRUE(chosen.has_value());
  EXPECT_NEAR(planes[*chosen].camera_height_m, 2.5, 0.01);
  EXPECT_NEAR(planes[*chosen].tilt_deg, 80, 0.5);
}

TEST(GroundPlane, DeterministicForASeed) {
  const Camera cam = camera(2.5, 35);
  const Table table{{-0.7, 1.4}, {0.2, 2.2}, 0.8};
  const auto points = cloud(cam, table, 0.9, 0.004, 0.05, 11);
  PlaneSearchConfig config;
  config.max_points = 5000;  // the subsample is drawn from the seed too
  const auto a = find_planes(points, config);
  const auto b = find_planes(points, config);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].inliers, b[i].inliers);
    EXPECT_EQ(a[i].plane.normal, b[i].plane.normal);
    EXPECT_EQ(a[i].plane.d, b[i].plane.d);
  }
}

TEST(GroundPlane, EmptyAndAllNanInputGiveNoPlanes) {
  EXPECT_TRUE(find_planes({}, PlaneSearchConfig{}).empty());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> nans(1000, Eigen::Vector3f(nan, 0, 1));
  EXPECT_TRUE(find_planes(nans, PlaneSearchConfig{}).empty());
  const std::vector<Eigen::Vector3f> two{{0, 0, 1}, {1, 0, 1}};
  EXPECT_TRUE(find_planes(two, PlaneSearchConfig{}).empty());
  // Coincident points: every sample is degenerate.
  const std::vector<Eigen::Vector3f> same(100, Eigen::Vector3f(0, 0, 2));
  EXPECT_TRUE(find_planes(same, PlaneSearchConfig{}).empty());
}

TEST(GroundPlane, ChooseGroundWithoutACandidate) {
  EXPECT_FALSE(choose_ground({}, GroundChoice{}).has_value());
  PlaneCandidate wall = describe_plane(GroundPlane{Eigen::Vector3d::UnitX(), 1.0});
  EXPECT_FALSE(choose_ground({wall}, GroundChoice{}).has_value());
  EXPECT_FALSE(choose_ground({wall}, GroundChoice{Eigen::Vector3d::Zero(), 45}).has_value());
}

TEST(GroundPlane, DescribePlaneOrientsTowardsTheCamera) {
  // The floor 2 m below a camera looking straight down, given with the normal pointing away.
  const PlaneCandidate c = describe_plane(GroundPlane{Eigen::Vector3d::UnitZ(), -2.0});
  EXPECT_NEAR(c.plane.normal.z(), -1.0, 1e-12);
  EXPECT_NEAR(c.camera_height_m, 2.0, 1e-12);
  EXPECT_NEAR(c.tilt_deg, 0.0, 1e-9);
  // A horizontal camera 1.5 m above the floor (y down): the floor's normal is -y.
  const PlaneCandidate h = describe_plane(GroundPlane{-Eigen::Vector3d::UnitY(), 1.5});
  EXPECT_NEAR(h.tilt_deg, 90.0, 1e-9);
  EXPECT_NEAR(h.centroid.y(), 1.5, 1e-12);
}

TEST(GroundPlane, ProblemsNameTheField) {
  EXPECT_TRUE(PlaneSearchConfig{}.problems().empty());
  auto contains = [](const std::vector<std::string>& lines, const std::string& word) {
    for (const auto& l : lines) {
      if (l.find(word) != std::string::npos) return true;
    }
    return false;
  };
  PlaneSearchConfig c;
  c.inlier_m = 0;
  c.max_planes = 0;
  c.min_inlier_fraction = 1.5;
  c.iterations = 0;
  c.max_points = 2;
  c.refine_rounds = -1;
  const auto p = c.problems();
  EXPECT_EQ(p.size(), 6u);
  for (const char* field : {"inlier_m", "max_planes", "min_inlier_fraction", "iterations",
                            "max_points", "refine_rounds"}) {
    EXPECT_TRUE(contains(p, field)) << field;
  }
  PlaneSearchConfig nan;
  nan.inlier_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(nan.problems(), "inlier_m"));
  EXPECT_THROW(find_planes({}, c), std::invalid_argument);
}

}  // namespace
}  // namespace ptg::detection
