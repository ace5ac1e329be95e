// The depth detectors inside the runtime: detector.topview_heads on a recorded ceiling Kinect
// of the doorway scenario finds the people crossing under it, in the world frame; the same
// recording with broken frames (an encoding it cannot read, data shorter than its size, no
// camera_info) is refused frame by frame, counted and logged, and the good frames still give
// detections; a graph without the camera's pose refuses every frame by name. detector.ground_based
// takes its floor from the calibration's ground_planes when the file has one for its camera.
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>

#include "components/api/registry.hpp"
#include "components/record/core/mcap.hpp"
#include "graph/check.hpp"
#include "graph/loader/calibration.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"
#include "idl/msgs/header.hpp"
#include "idl/msgs/serialize.hpp"
#include "tests/support/files.hpp"
#include "tests/support/rewrite_recording.hpp"
#include "tests/support/simulate.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

// The doorway's walls and lintel (configs/scenarios/doorway.yaml) with 5 cm around them, as
// configs/graphs/doorway_counter.yaml excludes them.
constexpr const char* kDoorFrame =
    "-0.05 2.875 0 2.45 3.125 2.9; 3.55 2.875 0 6.05 3.125 2.9; 2.35 2.875 2.05 3.65 3.125 2.9";

std::string source(const std::string& relative) {
  return (fs::path(PTG_SOURCE_DIR) / relative).string();
}

// `graph_ms` of graph time on the harness's manual clock.
std::string run(const fs::path& file, int graph_ms) {
  return testing::check_and_simulate(file, std::chrono::milliseconds(graph_ms));
}

std::string header(const std::string& name, bool calibrated) {
  return "graph: " + name + "\ndds: { domain: " + std::to_string(120 + getpid() % 40) +
         " }\nhosts: [h]\n" +
         (calibrated
              ? "frames: { calibration: " + source("configs/calibration/doorway.yaml") + " }\n"
              : "") +
         "components:\n";
}

// Detections of a recording, each item's world (x, y).
std::vector<std::pair<double, double>> detections_in(const fs::path& recording,
                                                     const std::string& on = "heads") {
  std::vector<std::pair<double, double>> out;
  const auto contents = record::McapReader().read_all(recording);
  std::map<std::uint16_t, std::string> topic;
  for (const auto& c : contents.channels) topic[c.id] = c.topic;
  for (const auto& m : contents.messages) {
    if (topic[m.channel_id] != on) continue;
    msg::Detections d;
    msgs::deserialize(m.payload, d);
    EXPECT_EQ(msgs::frame_id(d), "world");
    for (const auto& item : d.items()) out.emplace_back(item.centroid().x(), item.centroid().y());
  }
  return out;
}

class DepthDetectors : public ::testing::Test {
 protected:
  void SetUp() override {
    // The doorway's ceiling Kinect for 3 s of scenario time around the first crossings.
    std::ofstream(dir_.file("camera.yaml"))
        << header("record_ceiling", false)
        << "  ceiling: { type: sim.rgbd, host: h, params: { scenario: "
        << source("configs/scenarios/doorway.yaml")
        << ", camera: ceiling }, outputs: { depth: d, camera_info: ci } }\n"
        << "  rec: { type: sink.record, host: h, params: { file: " << recording().string()
        << " }, inputs: { depth_image: { topic: d, depth: 500 }, camera_info: { topic: ci, "
           "depth: 500 } } }\n";
    run(dir_.file("camera.yaml"), 3000);
    ASSERT_TRUE(fs::exists(recording()));
  }

  fs::path recording() const { return dir_.file("ceiling.mcap"); }

  // Plays `file` into detector.topview_heads and records its detections.
  std::string detect(const fs::path& file, bool calibrated, const std::string& log_name) {
    const auto graph = dir_.file(log_name + ".yaml");
    std::ofstream(graph)
        << header(log_name, calibrated)
        << "  play: { type: source.replay, host: h, params: { file: " << file.string()
        << " }, outputs: { depth_image: d, camera_info: ci } }\n"
        << "  heads: { type: detector.topview_heads, host: h, params: { exclude: \"" << kDoorFrame
        << "\" }, inputs: { depth: "
           "d, camera_info: ci }, outputs: { detections: heads } }\n"
        << "  rec: { type: sink.record, host: h, params: { file: "
        << dir_.file(log_name + "_heads.mcap").string()
        << " }, inputs: { detections: { topic: heads, depth: 500 } } }\n";
    return run(graph, 4000);
  }

  testing::TempDir dir_{"ptg_depth_detectors_"};
};

TEST_F(DepthDetectors, TopViewHeadsFindThePeopleUnderTheCeilingCamera) {
  const auto log = detect(recording(), true, "good");
  const auto found = detections_in(dir_.file("good_heads.mcap"));
  ASSERT_GT(found.size(), 5U) << log;
  for (const auto& [x, y] : found) {
    // Every crossing of the scenario walks x = 2.8 .. 3.2 through the door; the camera sees
    // about 1 m around (3, 3) at head height.
    EXPECT_NEAR(x, 3.0, 0.35);
    EXPECT_NEAR(y, 3.0, 1.3);
  }
  EXPECT_EQ(log.find("refused"), log.find("refused: 0"));
}

TEST_F(DepthDetectors, BrokenFramesAreRefusedOneByOneAndCounted) {
  // Every third depth frame in an encoding no detector reads, every third one cut short.
  const auto broken = dir_.file("broken.mcap");
  testing::rewrite_recording(recording(), broken, "d", [](int k, const auto& payload) {
    msg::DepthImage d;
    msgs::deserialize(payload, d);
    if (k % 3 == 1) d.encoding("8UC1");
    if (k % 3 == 2) d.data().resize(d.data().size() / 2);
    return msgs::serialize(d);
  });
  const auto log = detect(broken, true, "broken");
  EXPECT_NE(log.find("depth frame refused: encoding '8UC1', expected 16UC1 or 32FC1"),
            std::string::npos)
      << log;
  EXPECT_FALSE(detections_in(dir_.file("broken_heads.mcap")).empty()) << log;
  // The count at stop: about two thirds of the frames refused.
  EXPECT_NE(log.find("heads; refused: "), std::string::npos) << log;
}

TEST_F(DepthDetectors, WithoutTheCamerasPoseEveryFrameIsRefusedByName) {
  const auto log = detect(recording(), false, "uncalibrated");
  EXPECT_NE(log.find("depth frame refused: no pose for its camera"), std::string::npos) << log;
  EXPECT_NE(log.find("ceiling_optical"), std::string::npos) << log;
  EXPECT_TRUE(detections_in(dir_.file("uncalibrated_heads.mcap")).empty());
}

// The demo's kinect_a (2.6 m up, tilted) with its floor stored in the calibration 0.5 m too high
// (as a mistaken ptfloor pick would give): beside a second detector given the true floor as a
// param, on the same clouds, every person it finds is 0.5 m shorter: the stored plane is used.
TEST(GroundBasedDetector, TakesItsFloorFromTheCalibrationsGroundPlanes) {
  testing::TempDir dir("ptg_ground_planes_");
  files::Diagnostics d;
  const auto demo =
      graph::load_calibration_file(source("configs/calibration/demo.yaml"), {}, d).transforms;
  ASSERT_FALSE(d.has_errors()) << d.format();
  const auto camera = std::find_if(demo.begin(), demo.end(), [](const graph::StaticTransform& t) {
    return t.child == "kinect_a_optical";
  });
  ASSERT_NE(camera, demo.end());
  const Eigen::Quaterniond q(camera->rotation[3], camera->rotation[0], camera->rotation[1],
                             camera->rotation[2]);
  const Eigen::Vector3d up = q.conjugate() * Eigen::Vector3d::UnitZ();  // in the camera frame
  const double height = camera->translation[2];
  const auto rig = dir.file("rig.yaml");
  std::ofstream(rig) << testing::read_text(source("configs/calibration/demo.yaml"))
                     << "ground_planes:\n  - { frame: kinect_a_optical, plane: [" << up.x() << ", "
                     << up.y() << ", " << up.z() << ", " << height - 0.5 << "] }\n";
  const auto graph = dir.file("graph.yaml");
  std::ofstream(graph)
      << "graph: stored_floor\ndds: { domain: " << 160 + getpid() % 40
      << " }\nhosts: [h]\nframes: { calibration: " << rig.string() << " }\ncomponents:\n"
      << "  cam: { type: sim.rgbd, host: h, params: { scenario: "
      << source("configs/scenarios/demo.yaml") << ", camera: kinect_a }, outputs: { cloud: c } }\n"
      << "  stored: { type: detector.ground_based, host: h, params: { min_height_m: 1.0 }, "
         "inputs: { cloud: c }, outputs: { detections: s } }\n"
      << "  given: { type: detector.ground_based, host: h, params: { ground: plane, "
         "ground_plane: \""
      << up.x() << " " << up.y() << " " << up.z() << " " << height
      << "\" }, inputs: { cloud: c }, outputs: { detections: g } }\n"
      << "  rec_s: { type: sink.record, host: h, params: { file: " << dir.file("s.mcap").string()
      << " }, inputs: { detections: { topic: s, depth: 500 } } }\n"
      << "  rec_g: { type: sink.record, host: h, params: { file: " << dir.file("g.mcap").string()
      << " }, inputs: { detections: { topic: g, depth: 500 } } }\n";
  const auto log = run(graph, 3000);
  EXPECT_NE(log.find("ground from the calibration's ground_planes for 'kinect_a_optical'"),
            std::string::npos)
      << log;
  // Each detector's people by stamp.
  std::map<std::string, std::map<std::int64_t, std::vector<msg::Detection>>> people;
  for (const std::string name : {"s", "g"}) {
    for (const auto& m : record::McapReader().read_all(dir.file(name + ".mcap")).messages) {
      msg::Detections det;
      msgs::deserialize(m.payload, det);
      people[name][det.header().stamp_ns()] = det.items();
    }
  }
  std::size_t pairs = 0;
  double difference = 0;
  for (const auto& [stamp, given] : people["g"]) {
    for (const auto& a : given) {
      if (a.height_m() < 1.6) continue;  // whole people only (not cut by the image's edge)
      for (const auto& b : people["s"][stamp]) {
        if (std::hypot(a.bottom().x() - b.bottom().x(), a.bottom().y() - b.bottom().y()) > 0.2)
          continue;
        difference += a.height_m() - b.height_m();
        ++pairs;
      }
    }
  }
  ASSERT_GE(pairs, 5U) << log;
  EXPECT_NEAR(difference / static_cast<double>(pairs), 0.5, 0.05) << pairs << " pairs";
}

// A camera on a robot spinning at 0.5 rad/s among eight people standing 2.5 m around it, its pose
// (world -> robot_base) known 0.3 s late: detections placed with the pose at their own stamp
// wait for it and land on the people; with the latest pose they are dragged round by the 0.15 rad
// the robot turned meanwhile (seed 004 figures 26-28).
TEST(GroundBasedDetector, OnAMovingCameraWaitsForThePoseAtItsStamp) {
  testing::TempDir dir("ptg_moving_camera_");
  std::ofstream scenario(dir.file("ring.yaml"));
  scenario << "name: ring\nseed: 3\nduration_s: 30\nroom: { size: [8.0, 8.0, 3.0] }\n"
           << "cameras:\n  robot_camera: { model: kinect1, mount: robot, position: [0.30, 0.0, "
              "1.05], look_at: [3.30, 0.0, 1.05], seed: 4 }\npeople:\n";
  for (int k = 0; k < 8; ++k) {
    const double a = k * std::numbers::pi / 4;
    scenario << "  - { id: " << k + 1 << ", height_m: 1.75, path: { kind: stand, at: ["
             << 4 + 2.5 * std::cos(a) << ", " << 4 + 2.5 * std::sin(a) << "] } }\n";
  }
  scenario << "robot:\n  path: { kind: spin, at: [4.0, 4.0], heading_deg: 0, turn_rate_deg_s: "
              "28.65 }\n";
  scenario.close();
  // The camera on the base, as ptsim calibration writes it (configs/calibration/marker_spin.yaml).
  std::ofstream(dir.file("rig.yaml"))
      << "transforms:\n  - { parent: robot_base, child: robot_camera_optical, translation: [0.3, "
         "0, 1.05], rotation: [0.5, -0.5, 0.5, -0.5] }\n";
  const auto ring = dir.file("ring.yaml").string();
  const auto graph = dir.file("moving.yaml");
  std::ofstream(graph)
      << "graph: moving\ndds: { domain: " << 160 + getpid() % 40 << " }\nhosts: [h]\n"
      << "frames: { calibration: " << dir.file("rig.yaml").string() << ", topics: [tf] }\n"
      << "components:\n"
      << "  cam: { type: sim.rgbd, host: h, params: { scenario: " << ring
      << ", camera: robot_camera, cloud_colour: false }, outputs: { cloud: points } }\n"
      << "  truth: { type: sim.truth, host: h, params: { scenario: " << ring
      << ", robot_frames_delay_s: 0.3 }, outputs: { truth: gt, robot_frames: tf } }\n"
      << "  at_stamp: { type: detector.ground_based, host: h, params: { pose_at: stamp, "
         "pose_wait_s: 0.6 }, inputs: { cloud: points }, outputs: { detections: d_stamp } }\n"
      << "  latest: { type: detector.ground_based, host: h, params: { pose_at: latest }, "
         "inputs: { cloud: points }, outputs: { detections: d_latest } }\n"
      << "  rec: { type: sink.record, host: h, params: { file: " << dir.file("stamp.mcap").string()
      << " }, inputs: { detections: { topic: d_stamp, depth: 500 } } }\n"
      << "  rec_latest: { type: sink.record, host: h, params: { file: "
      << dir.file("latest.mcap").string()
      << " }, inputs: { detections: { topic: d_latest, depth: 500 } } }\n";
  const auto checked = graph::check_graph_file(graph, component::builtin_registry());
  ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  const auto log = testing::simulate(checked.graph, std::chrono::milliseconds(3000));
  // Each detection's distance to the nearest of the (standing) people.
  const auto mean_error = [](const std::vector<std::pair<double, double>>& found) {
    double sum = 0;
    for (const auto& [x, y] : found) {
      double best = 1e9;
      for (int k = 0; k < 8; ++k) {
        const double a = k * std::numbers::pi / 4;
        best = std::min(best, std::hypot(x - 4 - 2.5 * std::cos(a), y - 4 - 2.5 * std::sin(a)));
      }
      sum += best;
    }
    return sum / static_cast<double>(found.size());
  };
  const auto at_stamp = detections_in(dir.file("stamp.mcap"), "d_stamp");
  const auto latest = detections_in(dir.file("latest.mcap"), "d_latest");
  ASSERT_GT(at_stamp.size(), 20U) << log;
  ASSERT_GT(latest.size(), 20U) << log;
  const double e_stamp = mean_error(at_stamp), e_latest = mean_error(latest);
  std::printf("moving camera, pose 0.3 s late: mean error %.3f m at the stamp, %.3f m latest\n",
              e_stamp, e_latest);
  EXPECT_LT(e_stamp, 0.2) << log;  // the single view's own bias: surfaces, people cut by the edges
  EXPECT_GT(e_latest, e_stamp + 0.15) << log;
  EXPECT_EQ(log.find(" 0 waited for their camera's pose"),
            log.rfind(" 0 waited for their camera's pose"))
      << "only the latest-pose detector never waits\n"
      << log;
}

}  // namespace
}  // namespace ptg
