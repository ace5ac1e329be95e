// `pteval poses` as a user runs it: recordings written here with a known robot path,
// pose estimates with known errors and tag detections by known cameras, so that every figure
// pteval prints is known beforehand; and the core functions it is built on.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "components/eval/core/pose_metrics.hpp"
#include "components/record/core/mcap.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/system.h"
#include "idl/msgs/schema.hpp"
#include "idl/msgs/serialize.hpp"
#include "idl/msgs/traits.hpp"
#include "tests/support/files.hpp"
#include "tests/support/run_program.hpp"
#include "tests/support/write_recording.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;
using eval::Pose;
using Recording = testing::RecordingWriter;

constexpr double kDegree = std::numbers::pi / 180;

Pose pose(const Eigen::Vector3d& position, double angle_rad, const Eigen::Vector3d& axis) {
  return {position, Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()))};
}

// ---- the core ----

TEST(PoseTruthAt, InterpolatesPositionLinearlyAndOrientationBySlerp) {
  const std::vector<eval::StampedPose> truth{
      {1000, pose({0, 0, 0}, 0, Eigen::Vector3d::UnitZ())},
      {2000, pose({1, 2, 0}, 40 * kDegree, Eigen::Vector3d::UnitZ())},
  };
  const auto at = eval::truth_at(truth, 1250, 1000);
  ASSERT_TRUE(at.pose);
  EXPECT_EQ(at.miss, eval::TruthMiss::kNone);
  EXPECT_EQ(at.gap_ns, 250);
  EXPECT_NEAR((at.pose->position - Eigen::Vector3d(0.25, 0.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(
      eval::orientation_error_deg(
          at.pose->orientation,
          pose(Eigen::Vector3d::Zero(), 10 * kDegree, Eigen::Vector3d::UnitZ()).orientation),
      0, 1e-9);
  // q and -q are one rotation: slerp takes the shorter way, not the 340 degrees round.
  std::vector<eval::StampedPose> flipped = truth;
  flipped[1].pose.orientation.coeffs() *= -1;
  const auto short_way = eval::truth_at(flipped, 1500, 1000);
  EXPECT_NEAR(
      eval::orientation_error_deg(
          short_way.pose->orientation,
          pose(Eigen::Vector3d::Zero(), 20 * kDegree, Eigen::Vector3d::UnitZ()).orientation),
      0, 1e-9);
  // On a sample: that sample, whatever the gap allowed.
  const auto on = eval::truth_at(truth, 2000, 0);
  ASSERT_TRUE(on.pose);
  EXPECT_EQ(on.pose->position, Eigen::Vector3d(1, 2, 0));
}

TEST(PoseTruthAt, LeavesOutStampsOutsideTheSpanOrTooFarFromTheNearerSample) {
  const std::vector<eval::StampedPose> truth{{1000, {}}, {2000, {}}, {2100, {}}};
  EXPECT_EQ(eval::truth_at(truth, 999, 1'000'000).miss, eval::TruthMiss::kOutsideSpan);
  EXPECT_EQ(eval::truth_at(truth, 2101, 1'000'000).miss, eval::TruthMiss::kOutsideSpan);
  EXPECT_EQ(eval::truth_at({}, 0, 1'000'000).miss, eval::TruthMiss::kOutsideSpan);
  // 400 from the nearer sample of a 1000 hole: kept with 400 allowed, not with 399.
  EXPECT_EQ(eval::truth_at(truth, 1400, 400).miss, eval::TruthMiss::kNone);
  const auto far = eval::truth_at(truth, 1400, 399);
  EXPECT_EQ(far.miss, eval::TruthMiss::kGapTooLarge);
  EXPECT_FALSE(far.pose);
  EXPECT_EQ(far.gap_ns, 400);
  EXPECT_EQ(eval::truth_at(truth, 2050, 50).miss, eval::TruthMiss::kNone);
}

TEST(PoseRaised, MovesAlongThePosesOwnUpAxis) {
  const Pose upright = pose({1, 2, 0}, 1.0, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR((eval::raised(upright, 1.1).position - Eigen::Vector3d(1, 2, 1.1)).norm(), 0, 1e-12);
  EXPECT_EQ(eval::raised(upright, 1.1).orientation.coeffs(), upright.orientation.coeffs());
  // Pitched by 90 degrees about y, the base's z axis is the world's x.
  const Pose pitched = pose({1, 2, 0}, std::numbers::pi / 2, Eigen::Vector3d::UnitY());
  EXPECT_NEAR((eval::raised(pitched, 0.5).position - Eigen::Vector3d(1.5, 2, 0)).norm(), 0, 1e-12);
}

TEST(PoseTagCoverage, AFaceCountsWhenTwoCamerasDetectTheSameTagId) {
  using eval::TagView;
  EXPECT_EQ(eval::tag_coverage({}).view, TagView::kNone);
  const std::vector<eval::CameraTags> nothing{{"a", {}}, {"b", {}}};
  EXPECT_EQ(eval::tag_coverage(nothing).view, TagView::kNone);
  EXPECT_EQ(eval::tag_coverage(nothing).cameras, 0U);
  const std::vector<eval::CameraTags> one{{"a", {1, 2}}, {"b", {}}};
  EXPECT_EQ(eval::tag_coverage(one).view, TagView::kOneCamera);
  // Two cameras, each its own face: no face is seen twice.
  const std::vector<eval::CameraTags> apart{{"a", {1}}, {"b", {2}}};
  const auto a = eval::tag_coverage(apart);
  EXPECT_EQ(a.view, TagView::kOneCamera);
  EXPECT_EQ(a.cameras, 2U);
  EXPECT_EQ(a.sharing, 0U);
  const std::vector<eval::CameraTags> shared{{"a", {1, 4}}, {"b", {2}}, {"c", {4}}};
  const auto s = eval::tag_coverage(shared);
  EXPECT_EQ(s.view, TagView::kTwoCameras);
  EXPECT_EQ(s.cameras, 3U);
  EXPECT_EQ(s.sharing, 2U);
  // One camera named twice is one camera: its tag is not seen by two.
  const std::vector<eval::CameraTags> twice{{"a", {1}}, {"a", {1}}};
  EXPECT_EQ(eval::tag_coverage(twice).view, TagView::kOneCamera);
}

TEST(PoseDistanceBin, OneMetreBinsAndTheRestFromFive) {
  EXPECT_EQ(eval::distance_bin(0.0), 0U);
  EXPECT_EQ(eval::distance_bin(0.999), 0U);
  EXPECT_EQ(eval::distance_bin(1.0), 1U);
  EXPECT_EQ(eval::distance_bin(4.99), 4U);
  EXPECT_EQ(eval::distance_bin(5.0), 5U);
  EXPECT_EQ(eval::distance_bin(250.0), 5U);
  EXPECT_EQ(eval::distance_bin(-0.1), eval::kDistanceBins);
  EXPECT_EQ(eval::distance_bin(std::nan("")), eval::kDistanceBins);
}

// ---- the command ----

constexpr std::int64_t kStart = 1'700'000'000'000'000'000;  // ns: any epoch time
constexpr std::int64_t kTruthPeriod = 33'333'333;           // sim.truth's 30 Hz
constexpr double kSpeed = 0.5;                              // m/s along x
constexpr double kYawRate = 0.5;                            // rad/s: the marker scenes' turns
constexpr double kCubeHeight = 1.1;                         // the scenario's centre_height_m

double seconds(std::int64_t stamp) {
  return static_cast<double>(stamp - kStart) / 1e9;
}

// The true robot base: from (1, 2) along x, turning on the spot as it goes.
Pose base_at(double t) {
  return pose({1 + kSpeed * t, 2, 0}, kYawRate * t, Eigen::Vector3d::UnitZ());
}
Pose cube_at(double t) {
  return eval::raised(base_at(t), kCubeHeight);
}

// cam_a at the cube's height, 0.5 m behind the path's start on its line: the cube centre is
// x - 0.5 m from it. cam_b is far to the side (7.5 m and more). cam_x is not in the scenario.
constexpr const char* kScenario = R"(name: poses_rig
seed: 1
duration_s: 12
room: { size: [12, 10, 3] }
cameras:
  cam_a: { model: rgb_fullhd, position: [0.5, 2, 1.1], look_at: [6, 2, 1.1] }
  cam_b: { model: rgb_fullhd, position: [3, 9.5, 2.5], look_at: [3, 0, 1.1] }
robot:
  path: { kind: waypoints, points: [[1, 2], [6, 2]], speed_mps: 0.5 }
  marker: { centre_height_m: 1.1, tag_ids: [0, 1, 2, 3, 4] }
)";

constexpr const char* kScenarioWithoutRobot = R"(name: no_robot
room: { size: [12, 10, 3] }
cameras:
  cam_a: { model: rgb_fullhd, position: [0.5, 2, 1.1], look_at: [6, 2, 1.1] }
)";

void set(msg::Pose3D& out, const Pose& p) {
  out.position().x(p.position.x());
  out.position().y(p.position.y());
  out.position().z(p.position.z());
  out.orientation().x(p.orientation.x());
  out.orientation().y(p.orientation.y());
  out.orientation().z(p.orientation.z());
  out.orientation().w(p.orientation.w());
}

msg::GroundTruth truth_message(std::int64_t stamp) {
  msg::GroundTruth g;
  g.header().stamp_ns(stamp);
  g.header().frame_id("world");
  g.has_robot(true);
  set(g.robot_pose(), base_at(seconds(stamp)));
  return g;
}

msg::PoseWithCovariance estimate_message(std::int64_t stamp, const Pose& p,
                                         const std::string& child,
                                         const std::string& parent = "world") {
  msg::PoseWithCovariance e;
  e.header().stamp_ns(stamp);
  e.header().frame_id(parent);
  e.child_frame_id(child);
  set(e.pose(), p);
  return e;
}

msg::TagDetections tags_message(std::int64_t stamp, const std::string& camera,
                                const std::vector<std::int32_t>& ids) {
  msg::TagDetections d;
  d.header().stamp_ns(stamp);
  d.header().frame_id(camera + "_optical");
  d.camera(camera);
  for (const auto id : ids) {
    msg::TagDetection t;
    t.id(id);
    d.items().push_back(t);
  }
  return d;
}

// The rig: 100 cube estimates at 10 Hz, each halfway between two truth messages, in three kinds
// by j % 3, each with its own error (offset sideways, rotated about x):
//   0: tag 1 seen by cam_a and cam_b (cam_b 2 ms late, and another image of cam_b 4 ms late that
//      saw tag 2: the nearer image counts), 0.5 cm and 0.2 degrees;
//   1: cam_b sees tag 2, cam_x tag 3, cam_a nothing: no face by two cameras, 2 cm and 0.5 deg;
//   2: both see tag 77, no tag of the cube, and tag 1 20 ms later (beyond the tolerance):
//      5 cm and 1 degree.
constexpr int kEstimates = 100;
constexpr std::int64_t kEstimatePeriod = 100'000'000;
constexpr std::int64_t kFirstEstimate = kStart + 16'666'667;
const double kOffsetM[3] = {0.005, 0.02, 0.05};
const double kAngleDeg[3] = {0.2, 0.5, 1.0};

std::int64_t estimate_stamp(int j) {
  return kFirstEstimate + j * kEstimatePeriod;
}

Pose estimated_cube(int j) {
  const Pose truth = cube_at(seconds(estimate_stamp(j)));
  Pose e = truth;
  e.position += Eigen::Vector3d(0, kOffsetM[j % 3], 0);
  e.orientation =
      truth.orientation * Eigen::AngleAxisd(kAngleDeg[j % 3] * kDegree, Eigen::Vector3d::UnitX());
  return e;
}

void write_rig(const fs::path& file) {
  Recording rec(file);
  for (std::int64_t i = 0; i * kTruthPeriod <= 10'100'000'000; ++i) {
    rec.write("sim/truth", truth_message(kStart + i * kTruthPeriod));
  }
  for (int j = 0; j < kEstimates; ++j) {
    const auto s = estimate_stamp(j);
    rec.write("fusion/pose", estimate_message(s, estimated_cube(j), "cube"));
    switch (j % 3) {
      case 0:
        rec.write("cam_a/tags", tags_message(s, "cam_a", {1, 0}));
        rec.write("cam_b/tags", tags_message(s + 2'000'000, "cam_b", {1}));
        rec.write("cam_b/tags", tags_message(s + 4'000'000, "cam_b", {2}));
        break;
      case 1:
        rec.write("cam_a/tags", tags_message(s, "cam_a", {}));
        rec.write("cam_b/tags", tags_message(s, "cam_b", {2}));
        rec.write("cam_x/tags", tags_message(s, "cam_x", {3}));
        break;
      default:
        rec.write("cam_a/tags", tags_message(s, "cam_a", {77}));
        rec.write("cam_b/tags", tags_message(s, "cam_b", {77}));
        rec.write("cam_a/tags", tags_message(s + 20'000'000, "cam_a", {1}));
        rec.write("cam_b/tags", tags_message(s + 20'000'000, "cam_b", {1}));
        break;
    }
  }
  rec.close();
}

class PtevalPoses : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_pteval_poses_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    rig_ = (dir_ / "rig.mcap").string();
    scenario_ = (dir_ / "rig.yaml").string();
    write_rig(rig_);
    std::ofstream(scenario_) << kScenario;
  }
  void TearDown() override { fs::remove_all(dir_); }

  static testing::ProgramRun pteval(std::vector<std::string> args) {
    args.insert(args.begin(), "poses");
    return testing::run_program(PTG_PTEVAL, std::move(args));
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // The JSON pteval wrote (JSON is YAML: yaml-cpp reads it).
  YAML::Node json(const std::string& name) const { return YAML::LoadFile(path(name)); }

  fs::path dir_;
  std::string rig_;
  std::string scenario_;
};

double rmse_of(const YAML::Node& row, const char* what) {
  return row[what]["rmse"].as<double>();
}

TEST_F(PtevalPoses, ScoresEachRowAgainstTheTruthAtTheEstimatesOwnStamp) {
  const auto r = pteval({rig_, "--scenario", scenario_, "--json", path("out.json")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("100 of 100 poses on fusion/pose against the robot truth on sim/truth"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the cube's truth is the base's raised 1.1 m "
                          "(robot.marker.centre_height_m of " +
                          scenario_ + ")"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("camera 'cam_x' is not in " + scenario_), std::string::npos) << r.output;
  // Each row's errors are exactly the ones put in: the truth interpolated at the stamp is the
  // truth there (linear motion, constant yaw rate).
  const std::regex two(
      "face in 2\\+ cameras +34 +0\\.0050 +0\\.50 +0\\.50 +0\\.50 +0\\.50 +0\\.200 +0\\.200 "
      "+0\\.200\n");
  EXPECT_TRUE(std::regex_search(r.output, two)) << r.output;
  const std::regex one(
      "no face in 2 cameras +33 +0\\.0200 +2\\.00 +2\\.00 +2\\.00 +2\\.00 +0\\.500 +0\\.500 "
      "+0\\.500\n");
  EXPECT_TRUE(std::regex_search(r.output, one)) << r.output;
  const std::regex none(
      "no tag \\(predicted\\) +33 +0\\.0500 +5\\.00 +5\\.00 +5\\.00 +5\\.00 +1\\.000 +1\\.000 "
      "+1\\.000\n");
  EXPECT_TRUE(std::regex_search(r.output, none)) << r.output;

  const auto j = json("out.json");
  EXPECT_EQ(j["metric"].as<std::string>(), "pose");
  EXPECT_EQ(j["estimates"].as<int>(), 100);
  EXPECT_EQ(j["scored"].as<int>(), 100);
  EXPECT_NEAR(j["cube_height_m"].as<double>(), 1.1, 1e-12);
  EXPECT_EQ(j["tags_topics"].size(), 3U);
  EXPECT_EQ(j["cube_tag_ids"].size(), 5U);
  const auto rows = j["rows"];
  const double all_cm =
      std::sqrt((34 * 0.5 * 0.5 + 33 * 2.0 * 2.0 + 33 * 5.0 * 5.0) / 100.0);  // 3.107 cm
  const double all_deg = std::sqrt((34 * 0.2 * 0.2 + 33 * 0.5 * 0.5 + 33 * 1.0 * 1.0) / 100.0);
  EXPECT_EQ(rows["all"]["poses"].as<int>(), 100);
  EXPECT_NEAR(rmse_of(rows["all"], "position_m"), all_cm / 100, 1e-9);
  EXPECT_NEAR(rmse_of(rows["all"], "orientation_deg"), all_deg, 1e-7);
  EXPECT_NEAR(rows["all"]["position_m"]["max"].as<double>(), 0.05, 1e-9);
  EXPECT_NEAR(rows["all"]["position_m"]["median"].as<double>(), 0.02, 1e-9);
  const std::map<std::string, int> kind{
      {"face_in_two_cameras", 0}, {"no_face_in_two_cameras", 1}, {"no_tag", 2}};
  for (const auto& [key, k] : kind) {
    EXPECT_EQ(rows[key]["poses"].as<int>(), k == 0 ? 34 : 33) << key;
    EXPECT_NEAR(rmse_of(rows[key], "position_m"), kOffsetM[k], 1e-9) << key;
    EXPECT_NEAR(rows[key]["position_m"]["mean"].as<double>(), kOffsetM[k], 1e-9) << key;
    EXPECT_NEAR(rmse_of(rows[key], "orientation_deg"), kAngleDeg[k], 1e-7) << key;
    EXPECT_NEAR(rows[key]["orientation_deg"]["max"].as<double>(), kAngleDeg[k], 1e-7) << key;
  }
  const auto per = j["per_pose"];
  ASSERT_EQ(per["position_m"].size(), 100U);
  for (int i = 0; i < kEstimates; ++i) {
    EXPECT_EQ(per["stamp_ns"][i].as<std::int64_t>(), estimate_stamp(i));
    EXPECT_NEAR(per["position_m"][i].as<double>(), kOffsetM[i % 3], 1e-9) << i;
    EXPECT_NEAR(per["orientation_deg"][i].as<double>(), kAngleDeg[i % 3], 1e-7) << i;
  }
  EXPECT_EQ(per["view"][0].as<std::string>(), "face_in_two_cameras");
  EXPECT_EQ(per["cameras"][0].as<int>(), 2);
  EXPECT_EQ(per["sharing_cameras"][0].as<int>(), 2);
  EXPECT_EQ(per["view"][1].as<std::string>(), "no_face_in_two_cameras");
  EXPECT_EQ(per["cameras"][1].as<int>(), 2) << "cam_b and cam_x; cam_a saw nothing";
  EXPECT_EQ(per["view"][2].as<std::string>(), "no_tag");
}

// Taking the truth message nearest in time, as pteval did before, charges the estimator for the
// robot's motion between the truth's samples: on this rig that is visibly more than the error.
TEST_F(PtevalPoses, InterpolationIsWhatMakesTheFiguresExact) {
  const auto r = pteval({rig_, "--scenario", scenario_, "--json", path("out.json")});
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = json("out.json")["rows"];
  double position_sq = 0, orientation_sq = 0, nearest_position_sq = 0, nearest_orientation_sq = 0;
  for (int j = 0; j < kEstimates; ++j) {
    const auto s = estimate_stamp(j);
    const std::int64_t i = (s - kStart + kTruthPeriod / 2) / kTruthPeriod;
    const Pose nearest = cube_at(seconds(kStart + i * kTruthPeriod));
    const Pose e = estimated_cube(j);
    nearest_position_sq += std::pow(eval::position_error_m(e, nearest), 2);
    nearest_orientation_sq +=
        std::pow(eval::orientation_error_deg(e.orientation, nearest.orientation), 2);
    position_sq += kOffsetM[j % 3] * kOffsetM[j % 3];
    orientation_sq += kAngleDeg[j % 3] * kAngleDeg[j % 3];
  }
  const double n = kEstimates;
  const double nearest_position = std::sqrt(nearest_position_sq / n);
  const double nearest_orientation = std::sqrt(nearest_orientation_sq / n);
  EXPECT_NEAR(rmse_of(rows["all"], "position_m"), std::sqrt(position_sq / n), 1e-9);
  EXPECT_NEAR(rmse_of(rows["all"], "orientation_deg"), std::sqrt(orientation_sq / n), 1e-7);
  // 8.3 mm and 0.48 degrees of motion in half a truth period: the nearest sample would be off.
  EXPECT_GT(nearest_position - rmse_of(rows["all"], "position_m"), 0.0005);
  EXPECT_GT(nearest_orientation - rmse_of(rows["all"], "orientation_deg"), 0.05);
  EXPECT_GT(nearest_position, 0.031);
}

TEST_F(PtevalPoses, BinsByTheDistanceToTheNearestCameraThatSawATag) {
  const auto r = pteval({rig_, "--scenario", scenario_, "--json", path("out.json")});
  ASSERT_EQ(r.status, 0) << r.output;
  // Kind 0 is seen by cam_a, at x - 0.5 = 0.508 + 0.05 j m; kind 1 by cam_b only (7.5 m and
  // more; cam_x is not in the scenario); kind 2 by no camera.
  const int two[6] = {4, 6, 7, 7, 6, 4};
  const int all[6] = {4, 6, 7, 7, 6, 4 + 33};
  const auto j = json("out.json");
  const auto bins = j["distance_bins"];
  ASSERT_EQ(bins.size(), 6U) << r.output;
  for (std::size_t b = 0; b < 6; ++b) {
    EXPECT_EQ(bins[b]["from_m"].as<double>(), static_cast<double>(b));
    EXPECT_EQ(bins[b]["face_in_two_cameras"]["poses"].as<int>(), two[b]) << b;
    EXPECT_EQ(bins[b]["all"]["poses"].as<int>(), all[b]) << b;
    EXPECT_NEAR(rmse_of(bins[b]["face_in_two_cameras"], "position_m"), 0.005, 1e-9) << b;
  }
  EXPECT_TRUE(bins[5]["to_m"].IsNull()) << "the last bin has no end";
  EXPECT_EQ(bins[4]["to_m"].as<double>(), 5.0);
  // The last bin: 4 poses at 0.5 cm and 33 at 2 cm.
  EXPECT_NEAR(rmse_of(bins[5]["all"], "position_m"),
              std::sqrt((4 * 0.005 * 0.005 + 33 * 0.02 * 0.02) / 37), 1e-9);
  EXPECT_EQ(j["without_distance"]["all"].as<int>(), 33);
  EXPECT_EQ(j["without_distance"]["face_in_two_cameras"].as<int>(), 0);
  const auto per = j["per_pose"];
  EXPECT_NEAR(per["distance_m"][0].as<double>(), 1 + kSpeed * 0.016666667 - 0.5, 1e-6);
  EXPECT_EQ(per["nearest_camera"][0].as<std::string>(), "cam_a");
  EXPECT_EQ(per["nearest_camera"][1].as<std::string>(), "cam_b");
  EXPECT_TRUE(per["distance_m"][2].IsNull());
  const std::regex first_bin("\\[0, 1\\) +4 +0\\.50 +0\\.200 +4 +0\\.50 +0\\.200\n");
  EXPECT_TRUE(std::regex_search(r.output, first_bin)) << r.output;
  EXPECT_NE(r.output.find("no distance: 33 poses"), std::string::npos) << r.output;
}

// A camera riding on the robot has no fixed position: the poses it alone saw have no distance.
TEST_F(PtevalPoses, LeavesCamerasOnTheRobotOutOfTheDistances) {
  std::string text = kScenario;
  const std::string fixed_b =
      "cam_b: { model: rgb_fullhd, position: [3, 9.5, 2.5], look_at: [3, 0, 1.1] }";
  text.replace(text.find(fixed_b), fixed_b.size(),
               "cam_b: { model: rgb_fullhd, mount: robot, position: [0.2, 0, 1.0], "
               "look_at: [1, 0, 1.0] }");
  const auto file = path("mounted.yaml");
  std::ofstream(file) << text;
  const auto r = pteval({rig_, "--scenario", file, "--json", path("out.json")});
  if (r.status == 2 && r.output.find("unknown key 'mount'") != std::string::npos) {
    GTEST_SKIP() << "the scenario format has no camera mount yet: " << r.output;
  }
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(
      r.output.find("camera 'cam_b' rides on the robot in " + file + ": left out of the distances"),
      std::string::npos)
      << r.output;
  const auto j = json("out.json");
  EXPECT_EQ(j["without_distance"]["all"].as<int>(), 66) << "kinds 1 and 2";
  EXPECT_EQ(j["distance_bins"][5]["all"]["poses"].as<int>(), 4);
  EXPECT_EQ(j["rows"]["face_in_two_cameras"]["poses"].as<int>(), 34) << "it still sees tags";
}

TEST_F(PtevalPoses, WithoutTheScenarioAnyTagIdCountsAndThereAreNoDistances) {
  const auto r = pteval({rig_, "--cube-height", "1.1", "--json", path("out.json")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("is not in"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("per distance: needs --scenario FILE"), std::string::npos) << r.output;
  const auto j = json("out.json");
  // Tag 77, seen by both cameras in kind 2, is a face now.
  EXPECT_EQ(j["rows"]["face_in_two_cameras"]["poses"].as<int>(), 67);
  EXPECT_EQ(j["rows"]["no_tag"]["poses"].as<int>(), 0);
  EXPECT_EQ(j["distance_bins"].size(), 0U);
  EXPECT_TRUE(j["without_distance"].IsNull());
  EXPECT_EQ(j["cube_height_from"].as<std::string>(), "--cube-height");
  // --cube-height wins over the scenario's: 10 cm higher, every pose is 10 cm further off.
  const auto higher = pteval(
      {rig_, "--scenario", scenario_, "--cube-height", "1.2", "--json", path("higher.json")});
  ASSERT_EQ(higher.status, 0) << higher.output;
  EXPECT_NEAR(rmse_of(json("higher.json")["rows"]["no_tag"], "position_m"), std::hypot(0.05, 0.1),
              1e-9);
}

TEST_F(PtevalPoses, OnlyTheTagTopicsNamedCount) {
  const auto r = pteval({rig_, "--scenario", scenario_, "--tags", "cam_a/tags", "--json",
                         path("out.json"), "--max-position-rmse", "0.01"});
  // cam_a alone never shares a face with anyone: the two-camera row is empty, and an empty row
  // misses its goal.
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("goal not met: face in 2+ cameras: position RMSE none > 1 cm "
                          "(--max-position-rmse 0.01, 0 poses)"),
            std::string::npos)
      << r.output;
  const auto j = json("out.json");
  EXPECT_EQ(j["tags_topics"].size(), 1U);
  EXPECT_EQ(j["rows"]["face_in_two_cameras"]["poses"].as<int>(), 0);
  EXPECT_EQ(j["rows"]["no_face_in_two_cameras"]["poses"].as<int>(), 34);
  EXPECT_FALSE(j["goals"]["met"].as<bool>());
  const auto missing = pteval({rig_, "--scenario", scenario_, "--tags", "cam_q/tags"});
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_NE(missing.output.find("no TagDetections topic 'cam_q/tags' (there is cam_a/tags, "
                                "cam_b/tags, cam_x/tags)"),
            std::string::npos)
      << missing.output;
}

TEST_F(PtevalPoses, GoalsApplyToTheTwoCameraRow) {
  const auto met = pteval({rig_, "--scenario", scenario_, "--max-position-rmse", "0.01",
                           "--max-orientation-rmse", "1", "--json", path("met.json")});
  EXPECT_EQ(met.status, 0) << met.output;
  EXPECT_EQ(met.output.find("goal not met"), std::string::npos) << met.output;
  const auto goals = json("met.json")["goals"];
  EXPECT_EQ(goals["row"].as<std::string>(), "face_in_two_cameras");
  EXPECT_EQ(goals["max_position_rmse_m"].as<double>(), 0.01);
  EXPECT_EQ(goals["max_orientation_rmse_deg"].as<double>(), 1.0);
  EXPECT_TRUE(goals["met"].as<bool>());

  const auto position = pteval({rig_, "--scenario", scenario_, "--max-position-rmse", "0.004"});
  EXPECT_EQ(position.status, 4) << position.output;
  EXPECT_NE(position.output.find("goal not met: face in 2+ cameras: position RMSE 0.500 cm > "
                                 "0.4 cm (--max-position-rmse 0.004, 34 poses)"),
            std::string::npos)
      << position.output;
  const auto orientation = pteval({rig_, "--scenario", scenario_, "--max-orientation-rmse", "0.1"});
  EXPECT_EQ(orientation.status, 4) << orientation.output;
  EXPECT_NE(orientation.output.find("goal not met: face in 2+ cameras: orientation RMSE 0.200 "
                                    "deg > 0.1 deg (--max-orientation-rmse 0.1, 34 poses)"),
            std::string::npos)
      << orientation.output;
  EXPECT_EQ(orientation.output.find("position RMSE"), std::string::npos) << orientation.output;
  EXPECT_EQ(pteval({rig_, "--scenario", scenario_, "--max-position-rmse", "-1"}).status, 1);
}

// A base estimator with no tag topics recorded: one row, and the goals apply to it.
TEST_F(PtevalPoses, WithoutTagsTheGoalsApplyToAllPoses) {
  const auto file = path("base.mcap");
  {
    Recording rec(file);
    for (std::int64_t i = 0; i <= 60; ++i) {
      rec.write("sim/truth", truth_message(kStart + i * kTruthPeriod));
    }
    for (int j = 0; j < 10; ++j) {
      const auto s = kFirstEstimate + j * 6 * kTruthPeriod;
      Pose e = base_at(seconds(s));
      e.position.x() += 0.02;
      e.orientation = e.orientation * Eigen::AngleAxisd(0.5 * kDegree, Eigen::Vector3d::UnitZ());
      rec.write("fusion/pose", estimate_message(s, e, "robot_base"));
    }
    rec.close();
  }
  const auto r = pteval({file, "--json", path("out.json")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("tags: no TagDetections topic recorded"), std::string::npos) << r.output;
  const std::regex row("all poses +10 +0\\.0200 +2\\.00 +2\\.00 +2\\.00 +2\\.00 +0\\.500");
  EXPECT_TRUE(std::regex_search(r.output, row)) << r.output;
  EXPECT_EQ(r.output.find("face in 2+"), std::string::npos) << r.output;
  const auto j = json("out.json");
  EXPECT_EQ(j["rows"].size(), 1U);
  EXPECT_TRUE(j["cube_height_m"].IsNull()) << "the base needs no height";
  EXPECT_EQ(j["goals"]["row"].as<std::string>(), "all");
  const auto missed = pteval({file, "--max-position-rmse", "0.015"});
  EXPECT_EQ(missed.status, 4) << missed.output;
  EXPECT_NE(missed.output.find("goal not met: all poses: position RMSE 2.000 cm > 1.5 cm"),
            std::string::npos)
      << missed.output;
  // --frame cube reads the same poses as the cube's: that needs the height.
  const auto cube = pteval({file, "--frame", "cube"});
  EXPECT_EQ(cube.status, 1) << cube.output;
}

TEST_F(PtevalPoses, LeavesOutAndCountsEstimatesWithoutTruthAtTheirStamp) {
  const auto file = path("gaps.mcap");
  const auto ms = [](double m) { return kStart + static_cast<std::int64_t>(m * 1e6); };
  {
    Recording rec(file);
    // Truth at 0, 33, 67, 100 ms, then only at 300 and 400 ms.
    for (const double t : {0.0, 33.333, 66.667, 100.0, 300.0, 400.0}) {
      rec.write("sim/truth", truth_message(ms(t)));
    }
    const auto on_path = [&](double t) { return base_at(seconds(ms(t))); };
    for (const double t : {-10.0, 450.0, 200.0, 140.0, 50.0, 300.0}) {
      rec.write("fusion/pose", estimate_message(ms(t), on_path(t), "robot_base"));
    }
    rec.write("fusion/pose", estimate_message(ms(60), on_path(60), "robot_base", "odom"));
    rec.close();
  }
  const auto r = pteval({file, "--json", path("out.json")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 of 7 poses"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("left out: 2 outside the truth's span, 1 more than 0.05 s from the "
                          "nearer truth message, 1 not in the world frame"),
            std::string::npos)
      << r.output;
  auto j = json("out.json");
  EXPECT_EQ(j["left_out"]["outside_truth"].as<int>(), 2);
  EXPECT_EQ(j["left_out"]["gap_too_large"].as<int>(), 1);
  EXPECT_EQ(j["left_out"]["not_world"].as<int>(), 1);
  // The truth is linear in x and yaw between its samples, even across the hole: no error.
  EXPECT_NEAR(j["rows"]["all"]["position_m"]["max"].as<double>(), 0, 1e-9);
  EXPECT_NEAR(j["rows"]["all"]["orientation_deg"]["max"].as<double>(), 0, 1e-6);
  // 140 ms is 40 ms from the nearer truth message.
  const auto strict = pteval({file, "--max-gap-s", "0.03", "--json", path("strict.json")});
  ASSERT_EQ(strict.status, 0) << strict.output;
  j = json("strict.json");
  EXPECT_EQ(j["scored"].as<int>(), 2);
  EXPECT_EQ(j["left_out"]["gap_too_large"].as<int>(), 2);
  EXPECT_EQ(j["max_gap_s"].as<double>(), 0.03);
  // An estimate on a truth message needs no gap at all.
  const auto on = pteval({file, "--max-gap-s", "0", "--json", path("on.json")});
  ASSERT_EQ(on.status, 0) << on.output;
  EXPECT_EQ(json("on.json")["scored"].as<int>(), 1);
}

TEST_F(PtevalPoses, SaysWhatIsMissingForTheCubeOrAnUnknownFrame) {
  const auto no_height = pteval({rig_});
  EXPECT_EQ(no_height.status, 1) << no_height.output;
  EXPECT_NE(no_height.output.find("poses: the cube's truth needs its centre's height above the "
                                  "robot base: --scenario FILE (its robot.marker.centre_height_m)"
                                  " or --cube-height M"),
            std::string::npos)
      << no_height.output;
  const auto robotless = path("no_robot.yaml");
  std::ofstream(robotless) << kScenarioWithoutRobot;
  const auto no_robot = pteval({rig_, "--scenario", robotless});
  EXPECT_EQ(no_robot.status, 1) << no_robot.output;
  EXPECT_NE(no_robot.output.find("(" + robotless + " has no robot)"), std::string::npos)
      << no_robot.output;
  // Read as the base's poses they need no height, but the distances from the cube do.
  const auto robotless_base = pteval({rig_, "--scenario", robotless, "--frame", "base"});
  EXPECT_EQ(robotless_base.status, 0) << robotless_base.output;
  EXPECT_NE(robotless_base.output.find("per distance: needs the cube's height: --cube-height M (" +
                                       robotless + " has no robot)"),
            std::string::npos)
      << robotless_base.output;
  // The poses read as the base's are 1.1 m off, and need no height.
  const auto as_base = pteval({rig_, "--frame", "base", "--json", path("base.json")});
  ASSERT_EQ(as_base.status, 0) << as_base.output;
  EXPECT_NEAR(rmse_of(json("base.json")["rows"]["no_face_in_two_cameras"], "position_m"),
              std::hypot(0.02, kCubeHeight), 1e-9);
  EXPECT_EQ(json("base.json")["frame"].as<std::string>(), "base");

  const auto file = path("marker.mcap");
  {
    Recording rec(file);
    rec.write("sim/truth", truth_message(kStart));
    rec.write("sim/truth", truth_message(kStart + kTruthPeriod));
    rec.write("fusion/pose", estimate_message(kStart + 1000, base_at(0), "marker_7"));
    rec.close();
  }
  const auto unknown = pteval({file});
  EXPECT_EQ(unknown.status, 1) << unknown.output;
  EXPECT_NE(unknown.output.find("fusion/pose: child_frame_id 'marker_7' is neither robot_base (or "
                                "base) nor cube: say --frame base or --frame cube"),
            std::string::npos)
      << unknown.output;
  EXPECT_EQ(pteval({file, "--frame", "base"}).status, 0);
  // 1 us from the truth: nothing scored is no figure, exit 2.
  const auto none = pteval({file, "--frame", "base", "--max-gap-s", "0"});
  EXPECT_EQ(none.status, 2) << none.output;
  EXPECT_NE(none.output.find("no pose has truth at its stamp"), std::string::npos) << none.output;
  const auto bad = pteval({file, "--frame", "chassis"});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("poses: --frame: expected base or cube, got 'chassis'"),
            std::string::npos)
      << bad.output;
}

}  // namespace
}  // namespace ptg
