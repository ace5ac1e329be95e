// marker.tag_detector and marker.fusion on the deterministic harness: the simulated FullHD camera
// of marker_bench sees the cube's front face 0.5 to 2 m away; the fused cube poses agree with the
// simulator's truth. Broken images (an unknown encoding, cut data, another size), tags of another
// cube, a camera without a pose and a detector without camera_info are refused by name and
// counted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "components/api/registry.hpp"
#include "components/eval/core/pose_metrics.hpp"
#include "components/record/core/mcap.hpp"
#include "graph/check.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"
#include "idl/fastdds/system.h"
#include "idl/msgs/geometry.hpp"
#include "idl/msgs/header.hpp"
#include "idl/msgs/serialize.hpp"
#include "tests/support/rewrite_recording.hpp"
#include "tests/support/simulate.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

std::string source(const std::string& relative) {
  return (fs::path(PTG_SOURCE_DIR) / relative).string();
}

std::string header(const std::string& name, bool calibrated) {
  return "graph: " + name + "\ndds: { domain: " + std::to_string(80 + getpid() % 40) +
         " }\nhosts: [h]\n" +
         (calibrated
              ? "frames: { calibration: " + source("configs/calibration/marker_bench.yaml") + " }\n"
              : "") +
         "components:\n";
}

// `ms` of graph time on the harness's manual clock.
std::string run(const fs::path& file, int ms) {
  return testing::check_and_simulate(file, std::chrono::milliseconds(ms));
}

template <class T>
std::vector<T> messages(const fs::path& recording, const std::string& topic) {
  std::vector<T> out;
  if (!fs::exists(recording)) return out;
  const auto contents = record::McapReader().read_all(recording);
  std::map<std::uint16_t, std::string> topic_of;
  for (const auto& c : contents.channels) topic_of[c.id] = c.topic;
  for (const auto& m : contents.messages) {
    if (topic_of[m.channel_id] != topic) continue;
    T message;
    msgs::deserialize(m.payload, message);
    out.push_back(std::move(message));
  }
  return out;
}

class MarkerComponents : public ::testing::Test {
 protected:
  // The camera, its tag detector and the fusion live; poses, tags and truth recorded.
  std::string run_live(const std::string& name, const std::string& cube, bool calibrated, int ms) {
    const auto file = dir_.file(name + ".yaml");
    std::ofstream(file)
        << header(name, calibrated) << "  cam: { type: sim.rgb, host: h, params: { scenario: "
        << source("configs/scenarios/marker_bench.yaml")
        << ", camera: marker_cam }, outputs: { image: img, camera_info: ci } }\n"
        << "  tags: { type: marker.tag_detector, host: h, inputs: { image: img, camera_info: ci "
           "}, outputs: { tags: tags } }\n"
        << "  fusion: { type: marker.fusion, host: h, params: { cube: " << cube
        << ", pose_frame: cube }, inputs: { tags: tags }, outputs: { pose: pose, transforms: tf "
           "} }\n"
        << "  truth: { type: sim.truth, host: h, params: { scenario: "
        << source("configs/scenarios/marker_bench.yaml") << " }, outputs: { truth: gt } }\n"
        << "  rec: { type: sink.record, host: h, params: { file: "
        << dir_.file(name + ".mcap").string()
        << " }, inputs: { pose_with_covariance: { topic: pose, depth: 1000 }, tag_detections: { "
           "topic: tags, depth: 1000 }, ground_truth: { topic: gt, depth: 1000 }, transforms: { "
           "topic: tf, depth: 1000 } } }\n";
    return run(file, ms);
  }

  testing::TempDir dir_{"ptg_marker_components_"};
};

// The truth's cube centre (base raised by the scenario's 1.10 m) interpolated at `stamp`.
std::optional<eval::Pose> cube_truth(const std::vector<msg::GroundTruth>& truth,
                                     std::int64_t stamp) {
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const auto t0 = truth[i - 1].header().stamp_ns(), t1 = truth[i].header().stamp_ns();
    if (stamp < t0 || stamp > t1 || t1 == t0) continue;
    const double w = static_cast<double>(stamp - t0) / static_cast<double>(t1 - t0);
    const auto a = msgs::to_isometry(truth[i - 1].robot_pose());
    const auto b = msgs::to_isometry(truth[i].robot_pose());
    eval::Pose p;
    p.position = (1 - w) * a.translation() + w * b.translation() + Eigen::Vector3d(0, 0, 1.10);
    p.orientation = Eigen::Quaterniond(a.linear()).slerp(w, Eigen::Quaterniond(b.linear()));
    return p;
  }
  return std::nullopt;
}

TEST_F(MarkerComponents, FusedCubePosesAgreeWithTheSimulatorsTruth) {
  const auto log = run_live("live", source("configs/markers/cube.yaml"), true, 5000);
  const auto recording = dir_.file("live.mcap");
  const auto poses = messages<msg::PoseWithCovariance>(recording, "pose");
  const auto tags = messages<msg::TagDetections>(recording, "tags");
  const auto truth = messages<msg::GroundTruth>(recording, "gt");
  ASSERT_GT(poses.size(), 30U) << log;  // 2.5 s of scenario at 30 Hz: about 70
  ASSERT_FALSE(tags.empty());
  EXPECT_EQ(msgs::frame_id(tags.front()), "marker_cam_optical");
  EXPECT_EQ(tags.front().camera().to_string(), "marker_cam");
  std::vector<eval::PosePair> pairs;
  for (const auto& p : poses) {
    EXPECT_EQ(msgs::frame_id(p), "world");
    EXPECT_EQ(p.child_frame_id().to_string(), "cube");
    // A covariance: symmetric, positive variances of millimetres to centimetres.
    EXPECT_GT(p.covariance()[0], 0);
    EXPECT_LT(p.covariance()[0], 1e-3);
    EXPECT_DOUBLE_EQ(p.covariance()[1], p.covariance()[6]);
    const auto t = cube_truth(truth, p.header().stamp_ns());
    if (!t) continue;
    const auto est = msgs::to_isometry(p.pose());
    pairs.push_back({{est.translation(), Eigen::Quaterniond(est.linear())}, *t});
  }
  ASSERT_GT(pairs.size(), 30U);
  const auto scored = eval::score_poses(pairs);
  std::printf(
      "one camera, cube 0.5-2 m: %zu poses, position RMSE %.2f cm, orientation RMSE %.2f "
      "deg\n",
      scored.position.count, 100 * scored.position.rmse, scored.orientation.rmse);
  EXPECT_LT(scored.position.rmse, 0.015) << log;
  EXPECT_LT(scored.orientation.rmse, 1.5) << log;
  // The transforms carry the dynamic world -> cube and the static cube -> robot_base.
  const auto tf = messages<msg::Transforms>(recording, "tf");
  ASSERT_FALSE(tf.empty());
  bool chassis = false;
  for (const auto& item : tf.front().items()) {
    if (item.child_frame_id().to_string() == "robot_base") {
      chassis = true;
      EXPECT_TRUE(item.is_static());
      EXPECT_NEAR(item.translation().z(), -1.10, 1e-9);
    }
  }
  EXPECT_TRUE(chassis);
}

TEST_F(MarkerComponents, TagsOfAnotherCubeAndCamerasWithoutAPoseAreCounted) {
  // A cube whose tags are 5-9: the simulator's 0-4 are not on it.
  std::ofstream(dir_.file("other_cube.yaml"))
      << "cube_size_m: 0.30\ntag_size_m: 0.24\ntags:\n  - { id: 5, face: front }\n  - { id: 6, "
         "face: left }\n";
  const auto log = run_live("other", dir_.file("other_cube.yaml").string(), true, 2000);
  EXPECT_TRUE(messages<msg::PoseWithCovariance>(dir_.file("other.mcap"), "pose").empty());
  EXPECT_NE(log.find("fixes from 0 of"), std::string::npos) << log;
  EXPECT_EQ(log.find("ignored: 0 not on the cube"), std::string::npos) << log;

  const auto uncalibrated =
      run_live("uncalibrated", source("configs/markers/cube.yaml"), false, 1500);
  EXPECT_NE(uncalibrated.find("tags of 'marker_cam_optical' refused, no pose for the camera"),
            std::string::npos)
      << uncalibrated;
}

TEST_F(MarkerComponents, BrokenImagesAreRefusedByNameAndGoodOnesStillDetected) {
  // Frames recorded, the first twelve kept (how many more the recorder gets depends on the
  // machine: with 19 a CI run found the cube in only 2 of the 5 good ones), then three of every
  // four in an unknown encoding, cut short, or resized.
  const auto camera = dir_.file("camera.yaml");
  std::ofstream(camera) << header("camera", false)
                        << "  cam: { type: sim.rgb, host: h, params: { scenario: "
                        << source("configs/scenarios/marker_bench.yaml")
                        << ", camera: marker_cam }, outputs: { image: img, camera_info: ci } }\n"
                        << "  rec: { type: sink.record, host: h, params: { file: "
                        << dir_.file("camera.mcap").string()
                        << " }, inputs: { image: { topic: img, depth: 100 }, camera_info: { "
                           "topic: ci, depth: 100 } } }\n";
  const auto checked = graph::check_graph_file(camera, component::builtin_registry());
  ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  // 12 consecutive frames (75 MB; the recorder writes as it goes).
  (void)testing::simulate(
      checked.graph, std::chrono::seconds(4), {}, {},
      [](const harness::GraphHarness& h) { return h.emitted("cam", "image") >= 12; });
  const auto broken = dir_.file("broken.mcap");
  int good = 0, bad = 0;
  testing::rewrite_recording(
      dir_.file("camera.mcap"), broken, "img",
      [&](int k, const auto& payload) {
        msg::Image image;
        msgs::deserialize(payload, image);
        if (k % 4 == 1) image.encoding("rgba8");
        if (k % 4 == 2) image.data().resize(image.data().size() / 2);
        if (k % 4 == 3) {  // a 960x540 image against 1920x1080 intrinsics
          image.width(960);
          image.height(540);
          image.step(960 * 3);
          image.data().resize(960 * 540 * 3);
        }
        (k % 4 == 0 ? good : bad) += 1;
        return msgs::serialize(image);
      },
      12);
  ASSERT_GE(good, 3);
  const auto graph = dir_.file("replay.yaml");
  std::ofstream(graph) << header("replay", false)
                       << "  play: { type: source.replay, host: h, params: { file: "
                       << broken.string() << " }, outputs: { image: img, camera_info: ci } }\n"
                       << "  tags: { type: marker.tag_detector, host: h, inputs: { image: img, "
                          "camera_info: ci }, outputs: { tags: tags } }\n"
                       << "  rec: { type: sink.record, host: h, params: { file: "
                       << dir_.file("replay_tags.mcap").string()
                       << " }, inputs: { tag_detections: { topic: tags, depth: 100 } } }\n";
  const auto log = run(graph, 4000);
  // The log hears of refusals at most every 5 s; the count at stop has them all.
  const bool counted =
      log.find("refused " + std::to_string(bad) + " images") != std::string::npos ||
      log.find("refused " + std::to_string(bad + 1) + " images") != std::string::npos;
  EXPECT_TRUE(counted) << bad << " broken images\n" << log;
  EXPECT_NE(log.find("image refused: "), std::string::npos) << log;
  // Every good image gives a message (the first may come before its camera_info), and the cube
  // is found in them but for the first frames, where the cube 0.5 m away is cut by the image.
  const auto found = messages<msg::TagDetections>(dir_.file("replay_tags.mcap"), "tags");
  int with_tag = 0;
  for (const auto& t : found) with_tag += t.items().empty() ? 0 : 1;
  EXPECT_GE(found.size(), static_cast<std::size_t>(good - 1)) << log;
  EXPECT_LE(found.size(), static_cast<std::size_t>(good)) << log;
  EXPECT_GE(with_tag, good - 2) << log;
}

TEST(MarkerGraphs, ATagDetectorWithoutCameraInfoIsAnErrorAtCheckTime) {
  testing::TempDir dir("ptg_marker_graph_");
  const auto file = dir.file("no_info.yaml");
  std::ofstream(file) << "graph: no_info\nhosts: [h]\ncomponents:\n"
                      << "  cam: { type: sim.rgb, host: h, params: { scenario: "
                      << source("configs/scenarios/marker_bench.yaml")
                      << ", camera: marker_cam }, outputs: { image: img } }\n"
                      << "  tags: { type: marker.tag_detector, host: h, inputs: { image: img }, "
                         "outputs: { tags: tags } }\n";
  const auto checked = graph::check_graph_file(file, component::builtin_registry());
  const auto text = checked.diagnostics.format();
  EXPECT_TRUE(checked.diagnostics.has_errors());
  EXPECT_NE(text.find("camera_info"), std::string::npos) << text;
  EXPECT_NE(text.find("no_info.yaml:"), std::string::npos) << text;
}

}  // namespace
}  // namespace ptg
