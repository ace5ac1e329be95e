#include <gtest/gtest.h>

#include <cmath>

#include "graph/runtime/transform_buffer.hpp"

namespace ptg::runtime {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

Eigen::Isometry3d pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

Eigen::Isometry3d ok(const TransformResult& r) {
  if (const auto* e = std::get_if<TransformError>(&r)) {
    ADD_FAILURE() << e->message;
    return Eigen::Isometry3d::Identity();
  }
  return std::get<Eigen::Isometry3d>(r);
}

std::string error(const TransformResult& r) {
  const auto* e = std::get_if<TransformError>(&r);
  return e == nullptr ? "" : e->message;
}

TEST(TransformBuffer, ComposesStaticChainsBothWays) {
  TransformBuffer tf;
  tf.set_static("world", "rig", pose(1, 0, 0, 0));
  tf.set_static("rig", "kinect1", pose(0, 2, 1, M_PI / 2));
  const Eigen::Vector3d p(1, 0, 0);  // 1 m ahead along the camera's x
  const auto world_T_cam = ok(tf.lookup("world", "kinect1", 0));
  EXPECT_TRUE((world_T_cam * p).isApprox(Eigen::Vector3d(1, 3, 1)));
  const auto cam_T_world = ok(tf.lookup("kinect1", "world", 0));
  EXPECT_TRUE((cam_T_world * world_T_cam).isApprox(Eigen::Isometry3d::Identity()));
  tf.set_static("world", "kinect2", pose(5, 5, 0, 0));
  EXPECT_TRUE((ok(tf.lookup("kinect2", "kinect1", 0)) * p).isApprox(Eigen::Vector3d(-4, -2, 1)));
}

// Seed 004's drag: a camera on a robot turning at 0.5 rad/s. A detection stamped 100 ms ago
// must be transformed with the pose of 100 ms ago.
TEST(TransformBuffer, InterpolatesADynamicEdgeAtTheStamp) {
  TransformBuffer tf;
  for (int k = 0; k <= 10; ++k) {  // 10 Hz pose updates over 1 s
    tf.add("world", "robot_camera", k * kSecond / 10, pose(0.1 * k, 0, 0, 0.05 * k));
  }
  const auto at = ok(tf.lookup("world", "robot_camera", 450'000'000));  // between samples 4 and 5
  EXPECT_NEAR(at.translation().x(), 0.45, 1e-9);
  const double yaw = std::atan2(at.linear()(1, 0), at.linear()(0, 0));
  EXPECT_NEAR(yaw, 0.225, 1e-9);
  const auto latest = ok(tf.lookup("world", "robot_camera", kSecond));
  const Eigen::Vector3d person(3, 0, 0);  // 3 m ahead of the camera
  EXPECT_GT(((latest * person) - (at * person)).norm(), 0.3)
      << "using the latest pose instead would move the person by this much";
}

TEST(TransformBuffer, StampsOutsideTheWindowAreErrorsNamingIt) {
  TransformBuffer tf(2 * kSecond, 50'000'000);
  for (int k = 0; k <= 50; ++k) tf.add("world", "cube", k * kSecond / 10, pose(k, 0, 0, 0));
  // Kept: 3.0 .. 5.0 s.
  EXPECT_NE(error(tf.lookup("world", "cube", 2 * kSecond))
                .find("stamp 2.000 s is older than the transforms kept (buffered world -> cube "
                      "covers 3.000 s .. 5.000 s)"),
            std::string::npos)
      << error(tf.lookup("world", "cube", 2 * kSecond));
  EXPECT_NE(error(tf.lookup("world", "cube", 6 * kSecond)).find("is newer than the latest"),
            std::string::npos);
  EXPECT_NEAR(ok(tf.lookup("world", "cube", 5 * kSecond + 40'000'000)).translation().x(), 50, 1e-9)
      << "within tolerance the newest sample holds";
  tf.add("world", "cube", kSecond, pose(0, 0, 0, 0));  // older than the window
  EXPECT_EQ(tf.ignored_samples(), 1U);
}

TEST(TransformBuffer, OutOfOrderSamplesAreSorted) {
  TransformBuffer tf;
  tf.add("world", "cube", 2 * kSecond, pose(2, 0, 0, 0));
  tf.add("world", "cube", 0, pose(0, 0, 0, 0));
  tf.add("world", "cube", kSecond, pose(1, 0, 0, 0));
  EXPECT_NEAR(ok(tf.lookup("world", "cube", kSecond / 2)).translation().x(), 0.5, 1e-9);
}

TEST(TransformBuffer, UnknownAndUnconnectedFramesAreErrors) {
  TransformBuffer tf;
  tf.set_static("world", "kinect1", pose(0, 0, 0, 0));
  tf.set_static("robot", "robot_camera", pose(0, 0, 0, 0));
  EXPECT_EQ(error(tf.lookup("world", "kinect9", 0)),
            "unknown frame 'kinect9' (known: kinect1, robot, robot_camera, world)");
  EXPECT_EQ(error(tf.lookup("world", "robot_camera", 0)),
            "frames 'robot_camera' (tree of 'robot') and 'world' (tree of 'world') are not "
            "connected");
  EXPECT_THROW(tf.set_static("robot", "kinect1", pose(0, 0, 0, 0)), std::invalid_argument);
}

// What a detection newer than the newest pose can wait for: the oldest of the newest samples of
// the dynamic edges between the frames; static chains need no waiting; unconnected frames none.
TEST(TransformBuffer, NewestStampIsTheOldestNewestSampleOnThePath) {
  TransformBuffer tf;
  tf.set_static("world", "marker_cam", pose(1, 0, 0, 0));
  tf.set_static("cube", "robot_base", pose(0, 0, -1, 0));
  tf.set_static("robot_base", "robot_camera", pose(0.3, 0, 0.4, 0));
  for (int k = 0; k <= 4; ++k) tf.add("world", "cube", k * kSecond / 10, pose(0.1 * k, 0, 1, 0));
  tf.add("world", "odom", 7 * kSecond / 10, pose(0, 0, 0, 0));
  EXPECT_EQ(tf.newest_stamp("world", "robot_camera"), 400'000'000);
  EXPECT_EQ(tf.newest_stamp("robot_camera", "world"), 400'000'000);
  EXPECT_EQ(tf.newest_stamp("odom", "robot_camera"), 400'000'000);
  EXPECT_EQ(tf.newest_stamp("world", "marker_cam"), component::kLatestTransform);
  // Both below cube: the dynamic edge cancels out.
  EXPECT_EQ(tf.newest_stamp("robot_base", "robot_camera"), component::kLatestTransform);
  EXPECT_EQ(tf.newest_stamp("world", "nowhere"), std::nullopt);
  // The latest pose, whatever the stamp asked.
  EXPECT_NEAR(ok(tf.lookup("world", "cube", component::kLatestTransform)).translation().x(), 0.4,
              1e-12);
}

}  // namespace
}  // namespace ptg::runtime
