// The ground-based people detector's core on real data (PCL's five_people.pcd: exactly five
// people with the HOG stage, as PCL's own test) and on simulated Kinect clouds (people within
// 0.3 m on the floor, a camera tilted 35 degrees, people side by side), and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "components/detector/core/ground_based.hpp"
#include "components/detector/hog_classifier.hpp"
#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/scenario.hpp"
#include "components/sim/scenario_file.hpp"
#include "components/source/readers.hpp"
#include "idl/fastdds/sensors.h"
#include "tests/support/files.hpp"

namespace ptg::detection {
namespace {

namespace fs = std::filesystem;

// PCL's test of GroundBasedPeopleDetectionApp (../shared/data/README.md): its plane, with the
// normal pointing down the optical y; ours points up, to the camera.
GroundPlane five_people_ground() {
  const Eigen::Vector3d n(-0.0103586, 0.997011, 0.0765573);
  return {-n / n.norm(), 1.26614 / n.norm()};
}

struct Cloud {
  int width = 0, height = 0;
  std::vector<float> x, y, z;
  std::vector<std::uint8_t> rgb;
  CloudView view() const {
    return {width, height, x.data(), y.data(), z.data(), rgb.empty() ? nullptr : rgb.data()};
  }
};

Cloud from_message(const msg::PointCloud& m) {
  Cloud c;
  c.width = static_cast<int>(m.width());
  c.height = static_cast<int>(m.height());
  c.x = m.points().x();
  c.y = m.points().y();
  c.z = m.points().z();
  c.rgb = m.rgb();
  return c;
}

// A simulated Kinect's depth at scenario time t as an organized cloud in its optical frame.
Cloud render(sim::CameraSimulator& camera, double t) {
  const auto depth = camera.depth(t);
  const auto& in = camera.camera().depth;
  Cloud c;
  c.width = depth.width;
  c.height = depth.height;
  const auto n = depth.mm.size();
  c.x.resize(n);
  c.y.resize(n);
  c.z.resize(n);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const auto i = static_cast<std::size_t>(v * depth.width + u);
      if (depth.mm[i] == 0) {
        c.x[i] = c.y[i] = c.z[i] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      const double z = depth.mm[i] * 0.001;
      c.x[i] = static_cast<float>((u - in.cx) / in.fx * z);
      c.y[i] = static_cast<float>((v - in.cy) / in.fy * z);
      c.z[i] = static_cast<float>(z);
    }
  }
  return c;
}

GroundPlane floor_seen_by(const sim::Camera& camera) {
  return {camera.pose.linear().transpose() * Eigen::Vector3d::UnitZ(),
          camera.pose.translation().z()};
}

// How many of the people the camera sees (in the ideal rendering behind the frame: their head,
// the top 0.3 m, on at least 20 pixels and at least 1000 pixels of them in all, within 6 m)
// are found within 0.3 m on the floor, and how many detections are near nobody.
struct Score {
  int visible = 0, found = 0, false_detections = 0;
};
Score score(const std::vector<PersonDetection>& found, const sim::CameraSimulator& sim,
            const std::vector<sim::PersonState>& people) {
  const auto& camera = sim.camera();
  const auto& view = sim.last_depth_rendering();
  std::map<std::uint16_t, std::pair<int, int>> pixels;  // id -> (all, head)
  std::map<std::uint16_t, double> height_of;
  for (const auto& p : people) height_of[static_cast<std::uint16_t>(p.id)] = p.height_m;
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const auto i = static_cast<std::size_t>(v * view.width + u);
      const auto l = view.labels[i];
      if (!sim::label::is_person(l) || height_of.count(l) == 0) continue;
      const double z = view.z[i];
      const Eigen::Vector3d q((u - camera.depth.cx) / camera.depth.fx * z,
                              (v - camera.depth.cy) / camera.depth.fy * z, z);
      auto& [all, head] = pixels[l];
      ++all;
      if ((camera.pose * q).z() > height_of[l] - 0.3) ++head;
    }
  }
  Score s;
  std::vector<bool> used(found.size(), false);
  for (const auto& p : people) {
    if (!p.present) continue;
    const auto [all, head] = pixels[static_cast<std::uint16_t>(p.id)];
    const double range = (camera.pose.translation().head<2>() - p.xy).norm();
    if (all < 1000 || head < 20 || range > 6.0) continue;
    ++s.visible;
    for (std::size_t i = 0; i < found.size(); ++i) {
      const Eigen::Vector3d w = camera.pose * found[i].bottom;
      if (!used[i] && (w.head<2>() - p.xy).norm() < 0.3) {
        used[i] = true;
        ++s.found;
        break;
      }
    }
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (used[i]) continue;
    const Eigen::Vector3d w = camera.pose * found[i].bottom;
    const bool near_someone = std::any_of(people.begin(), people.end(), [&](const auto& p) {
      return p.present && (w.head<2>() - p.xy).norm() < 0.6;
    });
    if (!near_someone) ++s.false_detections;  // people half in view are not false
  }
  return s;
}

TEST(GroundBased, FindsPclsFivePeopleWithTheHogStage) {
  const auto file = testing::shared_data() / "pcl/five_people.pcd";
  const auto svm = testing::shared_data() / "pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  if (!fs::exists(file) || !fs::exists(svm)) GTEST_SKIP() << "../shared/data/pcl is absent";
  const auto cloud = from_message(source::read_pcd(file));
  ASSERT_EQ(cloud.width, 640);
  ASSERT_FALSE(cloud.rgb.empty());

  GroundBasedConfig config;
  config.min_height_m = 1.3;  // PCL's test
  GroundBasedDetector detector(config, five_people_ground());
  // Without the HOG every person-sized cluster stays: PCL's app finds 7 such (two of them far
  // back, 4.8 m away, which the HOG rejects).
  const auto clusters = detector.detect(cloud.view());
  EXPECT_EQ(clusters.size(), 7U);
  for (const auto& c : clusters) EXPECT_EQ(c.confidence, 1.0);

  const auto intrinsics = intrinsics_from_cloud(cloud.view());
  EXPECT_NEAR(intrinsics.fx, 525, 1);  // the PCL test's intrinsics, fitted from the points
  EXPECT_NEAR(intrinsics.cx, 319.5, 1);
  EXPECT_NEAR(intrinsics.cy, 239.5, 1);
  HogClassifier hog(svm);
  hog.set_image(cloud.width, cloud.height, cloud.rgb.data());
  const auto people = detector.detect(cloud.view(), intrinsics,
                                      [&](const PersonWindow& w) { return hog.evaluate(w); });
  ASSERT_EQ(people.size(), 5U);
  EXPECT_EQ(detector.stats().rejected_confidence, 2U);
  for (const auto& p : people) {
    EXPECT_GT(p.confidence, -1.5);
    EXPECT_GT(p.height_m, 1.6);  // standing adults
    EXPECT_LT(p.height_m, 1.9);
    EXPECT_LT(p.distance_m, 3.5);  // the five in front
    // On and above the plane the frame was measured with (refitted to the cloud's floor, within
    // a centimetre of PCL's).
    EXPECT_NEAR(detector.frame_ground().signed_height(p.bottom), 0.0, 1e-6);
    EXPECT_NEAR(detector.frame_ground().signed_height(p.top), p.height_m, 1e-6);
    EXPECT_NEAR(five_people_ground().signed_height(p.top), p.height_m, 0.02);
  }
  // Two people never share a place.
  for (std::size_t i = 0; i < people.size(); ++i) {
    for (std::size_t j = i + 1; j < people.size(); ++j) {
      EXPECT_GT((people[i].bottom - people[j].bottom).norm(), 0.3);
    }
  }
}

TEST(GroundBased, FindsSimulatedPeopleWithinThirtyCentimetres) {
  const auto scenario =
      sim::load_scenario_or_throw(fs::path(PTG_SOURCE_DIR) / "configs/scenarios/demo.yaml");
  sim::CameraSimulator camera(scenario, "kinect_a");
  // The demo's robot carries its marker cube 1.25 m high: people are taller than 1.3 m (PCL's
  // own lower limit) there.
  GroundBasedConfig config;
  config.min_height_m = 1.3;
  GroundBasedDetector detector(config, floor_seen_by(camera.camera()));
  Score total;
  for (double t = 1; t < 40; t += 1.3) {
    const auto cloud = render(camera, t);
    const auto s = score(detector.detect(cloud.view()), camera, camera.motion().people(t));
    total.visible += s.visible;
    total.found += s.found;
    total.false_detections += s.false_detections;
  }
  ASSERT_GT(total.visible, 40);
  EXPECT_GE(total.found, 0.95 * total.visible) << total.found << " of " << total.visible;
  EXPECT_EQ(total.false_detections, 0);
}

TEST(GroundBased, ACameraTiltedThirtyFiveDegreesStillDetects) {
  // A camera 3 m up, its optical axis 35 degrees below the horizon, three people standing 2.5 to
  // 4 m in front, two of them shoulder to shoulder (0.55 m apart).
  const std::string yaml = R"(name: tilted
seed: 3
duration_s: 10
room: { size: [8, 8, 3.2] }
cameras:
  tilted: { model: kinect1, position: [1.0, 4.0, 3.0], look_at: [5.0, 4.0, 0.199], seed: 1 }
people:
  - { id: 1, height_m: 1.85, path: { kind: stand, at: [3.0, 4.6] } }
  - { id: 2, height_m: 1.62, path: { kind: stand, at: [3.6, 3.4] } }
  - { id: 3, height_m: 1.75, path: { kind: stand, at: [3.6, 3.95] } }
)";
  files::Diagnostics diagnostics;
  const auto scenario = sim::parse_scenario(yaml, "tilted.yaml", diagnostics);
  ASSERT_FALSE(diagnostics.has_errors()) << diagnostics.format();
  sim::CameraSimulator camera(scenario, "tilted");
  const Eigen::Vector3d axis = camera.camera().pose.linear().col(2);
  ASSERT_NEAR(std::asin(-axis.z()) * 180 / std::numbers::pi, 35, 0.1);
  GroundBasedDetector detector({}, floor_seen_by(camera.camera()));
  int found = 0, visible = 0, false_detections = 0;
  for (double t = 0.5; t < 5; t += 0.5) {
    const auto cloud = render(camera, t);
    const auto s = score(detector.detect(cloud.view()), camera, camera.motion().people(t));
    visible += s.visible;
    found += s.found;
    false_detections += s.false_detections;
  }
  EXPECT_EQ(visible, 27);
  EXPECT_GE(found, 25);
  EXPECT_EQ(false_detections, 0);
}

TEST(GroundBased, BadInputIsCountedNeverACrash) {
  GroundBasedDetector detector({}, five_people_ground());
  EXPECT_TRUE(detector.detect(CloudView{}).empty());
  EXPECT_EQ(detector.stats().bad_frames, 1U);
  // All NaN: nothing, every point counted.
  Cloud nan;
  nan.width = 64;
  nan.height = 48;
  nan.x.assign(64 * 48, std::numeric_limits<float>::quiet_NaN());
  nan.y = nan.z = nan.x;
  EXPECT_TRUE(detector.detect(nan.view()).empty());
  EXPECT_EQ(detector.stats().non_finite_points, 64U * 48U);
  // Only floor: no people, no refit away from the plane.
  Cloud floor = nan;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const auto i = static_cast<std::size_t>(v * 64 + u);
      floor.z[i] = 2.0F + 0.05F * static_cast<float>(v);
      floor.x[i] = 0.02F * static_cast<float>(u - 32);
      const Eigen::Vector3d p(floor.x[i], 0, floor.z[i]);
      const auto g = five_people_ground();
      // y on the plane: n . p + d = 0
      floor.y[i] =
          static_cast<float>(-(g.normal.x() * p.x() + g.normal.z() * p.z() + g.d) / g.normal.y());
    }
  }
  EXPECT_TRUE(detector.detect(floor.view()).empty());
  EXPECT_EQ(detector.stats().ground_points, 64U * 48U);

  GroundBasedConfig bad;
  bad.voxel_m = 0;
  bad.min_height_m = 3;
  const auto problems = bad.problems();
  ASSERT_EQ(problems.size(), 2U);
  EXPECT_NE(problems[0].find("voxel_m"), std::string::npos);
  EXPECT_NE(problems[1].find("min_height_m"), std::string::npos);
  EXPECT_THROW(GroundBasedDetector(bad, five_people_ground()), std::invalid_argument);
  EXPECT_THROW(GroundBasedDetector({}, GroundPlane{Eigen::Vector3d(0, 2, 0), 1}),
               std::invalid_argument);
}

TEST(GroundBased, HogClassifierFileErrorsNameTheFile) {
  EXPECT_THROW(
      {
        try {
          HogClassifier("/nonexistent/svm.yaml");
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/svm.yaml"), std::string::npos);
          throw;
        }
      },
      std::runtime_error);
}

}  // namespace
}  // namespace ptg::detection
