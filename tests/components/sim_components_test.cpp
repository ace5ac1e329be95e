// The simulator's components on the deterministic harness: what they publish is the scenario at the
// instant their stamps say, counted from the run's origin, with truth that agrees with the
// images (checked on a recording of one run).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "components/api/registry.hpp"
#include "components/record/core/mcap.hpp"
#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/motion.hpp"
#include "components/sim/core/truth.hpp"
#include "components/sim/scenario_file.hpp"
#include "graph/check.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/sensors.h"
#include "idl/fastdds/system.h"
#include "idl/msgs/header.hpp"
#include "idl/msgs/serialize.hpp"
#include "tests/support/simulate.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

TEST(SimComponents, PublishTheScenarioAtTheirStampsWithConsistentTruth) {
  const auto dir = fs::temp_directory_path() / ("ptg_sim_components_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto scenario = fs::path(PTG_SOURCE_DIR) / "configs/scenarios/demo.yaml";
  const auto file = dir / "graph.yaml";
  const auto recording = dir / "run.mcap";
  std::ofstream(file)
      << "graph: sim_test\ndds: { domain: " << 60 + getpid() % 40 << " }\nhosts: [h]\ncomponents:\n"
      << "  tof: { type: sim.tof, host: h, params: { scenario: " << scenario.string()
      << ", camera: tof_top }, outputs: { frame: tof/frame, truth_mask: tof/mask } }\n"
      << "  truth: { type: sim.truth, host: h, params: { scenario: " << scenario.string()
      << ", delay_s: 0.5 }, outputs: { truth: truth, human_clouds: humans } }\n"
      << "  dets: { type: sim.detections, host: h, params: { miss_rate: 0, false_positives: 0 },"
      << " inputs: { truth: truth }, outputs: { detections: detections } }\n"
      << "  rec: { type: sink.record, host: h, params: { file: " << recording.string()
      << " }, inputs: { tof_frame: tof/frame, human_segmentation: tof/mask,"
      << " ground_truth: truth, human_clouds: humans, detections: detections } }\n";
  const auto checked = graph::check_graph_file(file, component::builtin_registry());
  ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  // The host starts 2 s into the scenario: every stamp is counted from the run's origin.
  harness::Options options;
  const std::int64_t origin = options.origin_ns;
  options.start_ns = origin + 2'000'000'000;
  (void)testing::simulate(checked.graph, std::chrono::milliseconds(1500), options);
  const auto contents = record::McapReader().read_all(recording);
  std::map<std::uint16_t, std::string> topic;
  for (const auto& c : contents.channels) topic[c.id] = c.topic;
  const sim::Motion motion(sim::load_scenario_or_throw(scenario));
  std::map<std::int64_t, msg::ToFFrame> frames;
  std::size_t truths = 0, masks = 0, clouds = 0, detections = 0;
  for (const auto& m : contents.messages) {
    const auto& t = topic[m.channel_id];
    if (t == "truth") {
      msg::GroundTruth g;
      msgs::deserialize(m.payload, g);
      const double s = static_cast<double>(g.header().stamp_ns() - origin) / 1e9;
      ASSERT_GT(s, 1.9);
      const auto people = motion.people(s);
      ASSERT_EQ(g.people().size(), 3U);
      for (std::size_t i = 0; i < people.size(); ++i) {
        EXPECT_NEAR(g.people()[i].position().x(), people[i].xy.x(), 1e-9);
        EXPECT_NEAR(g.people()[i].position().y(), people[i].xy.y(), 1e-9);
      }
      EXPECT_TRUE(g.has_robot());
      ++truths;
    } else if (t == "tof/frame") {
      msg::ToFFrame f;
      msgs::deserialize(m.payload, f);
      EXPECT_EQ(f.width(), 160U);
      frames.emplace(f.header().stamp_ns(), std::move(f));
    } else if (t == "tof/mask") {
      msg::HumanSegmentation mask;
      msgs::deserialize(m.payload, mask);
      const auto frame = frames.find(mask.header().stamp_ns());
      ASSERT_NE(frame, frames.end()) << "every mask belongs to a frame of the same stamp";
      std::size_t people_pixels = 0, with_depth = 0;
      for (std::size_t i = 0; i < mask.mask().size(); ++i) {
        if (mask.mask()[i] == 0) continue;
        ++people_pixels;
        with_depth += std::isfinite(frame->second.depth()[i]) ? 1 : 0;
      }
      EXPECT_GT(people_pixels, 20U) << "people are under the top-view camera";
      EXPECT_GT(with_depth, people_pixels * 9 / 10) << "a person's pixels have depth";
      std::uint32_t counted = 0;
      for (const auto& target : mask.targets()) counted += target.pixel_count();
      EXPECT_EQ(counted, people_pixels);
      ++masks;
    } else if (t == "humans") {
      msg::HumanClouds h;
      msgs::deserialize(m.payload, h);
      EXPECT_EQ(h.items().size(), 3U);
      // Posed as the people stood delay_s earlier, and stamped then.
      const double s = static_cast<double>(h.header().stamp_ns() - origin) / 1e9;
      const auto people = motion.people(s);
      for (std::size_t i = 0; i < h.items().size(); ++i) {
        EXPECT_NEAR(h.items()[i].centroid().x(), people[i].xy.x(), 0.15);
        EXPECT_GT(h.items()[i].points().x().size(), 300U);
      }
      ++clouds;
    } else if (t == "detections") {
      msg::Detections d;
      msgs::deserialize(m.payload, d);
      EXPECT_EQ(d.items().size(), 3U);  // no misses, no false positives asked
      ++detections;
    }
  }
  // 1.5 s of graph time at the components' rates (sim.truth 30 Hz, its delayed clouds 10 Hz,
  // the ToF camera's rate for its masks).
  EXPECT_EQ(truths, 45U);
  EXPECT_EQ(detections, truths);
  EXPECT_GT(masks, 20U);
  EXPECT_GT(clouds, 10U);
  fs::remove_all(dir);
}

TEST(SimComponents, CamerasSendExactlyTheCoresFramesOnTheRunsGrid) {
  const auto dir = fs::temp_directory_path() / ("ptg_sim_cameras_" + std::to_string(getpid()));
  fs::create_directories(dir);
  // The demo's rig with its marker camera at 640x360 (the same optics scaled): under the
  // sanitizers a FullHD frame takes long enough that a short run would see none.
  const auto scenario = dir / "demo_small.yaml";
  {
    std::ifstream in(fs::path(PTG_SOURCE_DIR) / "configs/scenarios/demo.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string camera = "    model: rgb_fullhd\n";
    const auto at = text.find(camera);
    ASSERT_NE(at, std::string::npos);
    text.insert(at + camera.size(), "    width: 640\n    height: 360\n");
    std::ofstream(scenario) << text;
  }
  const auto file = dir / "graph.yaml";
  const auto recording = dir / "cameras.mcap";
  std::ofstream(file) << "graph: sim_cameras\ndds: { domain: " << 20 + getpid() % 40
                      << " }\nhosts: [h]\ncomponents:\n"
                      << "  kinect: { type: sim.rgbd, host: h, params: { scenario: "
                      << scenario.string()
                      << ", camera: kinect_a }, outputs: { depth: k/depth, cloud: k/points,"
                      << " camera_info: k/info } }\n"
                      << "  hd: { type: sim.rgb, host: h, params: { scenario: " << scenario.string()
                      << ", camera: marker_cam }, outputs: { image: hd/image } }\n"
                      << "  rec: { type: sink.record, host: h, params: { file: "
                      << recording.string()
                      << " }, inputs: { depth_image: k/depth, point_cloud: k/points,"
                      << " camera_info: k/info, image: hd/image } }\n";
  const auto checked = graph::check_graph_file(file, component::builtin_registry());
  ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  harness::Options options;
  const std::int64_t origin = options.origin_ns;
  options.start_ns = origin + 3'000'000'000;
  (void)testing::simulate(checked.graph, std::chrono::milliseconds(500), options);
  const auto s = sim::load_scenario_or_throw(scenario);
  sim::CameraSimulator kinect(s, "kinect_a"), hd(s, "marker_cam");
  const auto& kc = kinect.camera();
  const auto contents = record::McapReader().read_all(recording);
  std::map<std::uint16_t, std::string> topic;
  for (const auto& c : contents.channels) topic[c.id] = c.topic;
  std::map<std::int64_t, msg::DepthImage> depths;
  std::size_t clouds = 0, images = 0, infos = 0;
  const auto scene_time = [&](std::int64_t stamp, const sim::Camera& c) {
    // Acquisition stamps: the tick (on the run's grid of 1 / fps) minus the camera's latency.
    const auto latency = static_cast<std::int64_t>(std::llround(c.latency_s * 1e9));
    const auto period = static_cast<std::int64_t>(std::llround(1e9 / c.fps));
    EXPECT_EQ((stamp + latency - origin) % period, 0) << c.name << " off the grid";
    return static_cast<double>(stamp - origin) / 1e9;
  };
  for (const auto& m : contents.messages) {
    const auto& t = topic[m.channel_id];
    if (t == "k/depth") {
      msg::DepthImage d;
      msgs::deserialize(m.payload, d);
      ASSERT_EQ(d.width(), 640U);
      EXPECT_EQ(d.encoding(), "16UC1");
      const auto expected = kinect.depth(scene_time(d.header().stamp_ns(), kc));
      ASSERT_EQ(d.data().size(), expected.mm.size() * 2);
      for (std::size_t i = 0; i < expected.mm.size(); i += 97) {
        ASSERT_EQ(d.data()[2 * i] | (d.data()[2 * i + 1] << 8), expected.mm[i]) << "pixel " << i;
      }
      depths.emplace(d.header().stamp_ns(), std::move(d));
    }
  }
  for (const auto& m : contents.messages) {  // clouds against the depth of the same frame
    const auto& t = topic[m.channel_id];
    if (t == "k/points") {
      msg::PointCloud c;
      msgs::deserialize(m.payload, c);
      const auto depth = depths.find(c.header().stamp_ns());
      ASSERT_NE(depth, depths.end()) << "every cloud has the depth image of its frame";
      for (std::size_t i = 0; i < c.points().z().size(); i += 13) {
        const int mm = depth->second.data()[2 * i] | (depth->second.data()[2 * i + 1] << 8);
        if (mm == 0) {
          EXPECT_TRUE(std::isnan(c.points().z()[i]));
        } else {
          EXPECT_NEAR(c.points().z()[i], mm / 1000.0, 1e-6);
          const int u = static_cast<int>(i % 640);
          EXPECT_NEAR(c.points().x()[i], (u - kc.depth.cx) / kc.depth.fx * mm / 1000.0, 1e-5);
        }
      }
      ++clouds;
    }
  }
  for (const auto& m : contents.messages) {
    const auto& t = topic[m.channel_id];
    if (t == "k/info") {
      msg::CameraInfo info;
      msgs::deserialize(m.payload, info);
      EXPECT_EQ(info.k()[0], kc.depth.fx);
      EXPECT_EQ(info.k()[2], kc.depth.cx);
      EXPECT_EQ(info.k()[5], kc.depth.cy);
      ++infos;
    } else if (t == "hd/image") {
      msg::Image image;
      msgs::deserialize(m.payload, image);
      ASSERT_EQ(image.width(), 640U);
      EXPECT_EQ(image.encoding(), "rgb8");
      if (images == 0) {
        EXPECT_EQ(image.data(), hd.colour(scene_time(image.header().stamp_ns(), hd.camera())))
            << "the same scene, seed and frame give the same bytes";
      }
      ++images;
    }
  }
  // Every frame of the 0.5 s run: each tick of the camera's period on the run's grid.
  const auto frames_in = [&](const sim::Camera& c) {
    const auto period = static_cast<std::int64_t>(std::llround(1e9 / c.fps));
    const std::int64_t start = *options.start_ns - origin;
    return static_cast<std::size_t>((start + 500'000'000) / period - start / period);
  };
  EXPECT_EQ(depths.size(), frames_in(kc));
  EXPECT_EQ(clouds, depths.size());
  EXPECT_EQ(infos, depths.size());
  EXPECT_EQ(images, frames_in(hd.camera()));
  fs::remove_all(dir);
}

// marker_spin.yaml: the robot spins at 0.5 rad/s with its Kinect v1 mounted on the base. Its
// depth images are the core's frames at their stamps (the pose of that instant), camera-seen
// detections follow the camera round, and the odometry carries the turn rate.
TEST(SimComponents, ACameraOnTheSpinningRobotSeesFromThePoseOfEachStamp) {
  const auto dir = fs::temp_directory_path() / ("ptg_sim_mounted_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto scenario = fs::path(PTG_SOURCE_DIR) / "configs/scenarios/marker_spin.yaml";
  const auto file = dir / "graph.yaml";
  const auto recording = dir / "mounted.mcap";
  std::ofstream(file)
      << "graph: sim_mounted\ndds: { domain: " << 140 + getpid() % 40
      << " }\nhosts: [h]\ncomponents:\n"
      << "  eye: { type: sim.rgbd, host: h, params: { scenario: " << scenario.string()
      << ", camera: robot_camera, publish_cloud: false }, outputs: { depth: "
      << "eye/depth } }\n"
      << "  truth: { type: sim.truth, host: h, params: { scenario: " << scenario.string()
      << " }, outputs: { truth: truth, odometry: odom } }\n"
      << "  dets: { type: sim.detections, host: h, params: { scenario: " << scenario.string()
      << ", camera: robot_camera, noise_m: 0, miss_rate: 0,"
      << " false_positives: 0 }, inputs: { truth: truth }, outputs: { detections:"
      << " detections } }\n"
      << "  rec: { type: sink.record, host: h, params: { file: " << recording.string()
      << " }, inputs: { depth_image: eye/depth, ground_truth: truth, odometry: odom,"
      << " detections: detections } }\n";
  const auto checked = graph::check_graph_file(file, component::builtin_registry());
  ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  // The robot turns away from person 1, 2 m ahead at t = 0 (out of the Kinect's 31 deg
  // half-angle after about 1.1 s): 1.7 s of scenario time from the run's start see both.
  const harness::Options options;
  const std::int64_t origin = options.origin_ns;
  (void)testing::simulate(checked.graph, std::chrono::milliseconds(1700), options);
  const auto s = sim::load_scenario_or_throw(scenario);
  sim::CameraSimulator eye(s, "robot_camera");
  const auto& camera = eye.camera();
  const sim::Motion motion(s);
  const auto contents = record::McapReader().read_all(recording);
  std::map<std::uint16_t, std::string> topic;
  for (const auto& c : contents.channels) topic[c.id] = c.topic;
  std::size_t depths = 0, odometry = 0, detections = 0, mismatched = 0, seen = 0, unseen = 0;
  for (const auto& m : contents.messages) {
    const auto& t = topic[m.channel_id];
    if (t == "eye/depth") {
      msg::DepthImage d;
      msgs::deserialize(m.payload, d);
      EXPECT_EQ(msgs::frame_id(d), "robot_camera_optical");
      const auto expected = eye.depth(static_cast<double>(d.header().stamp_ns() - origin) / 1e9);
      ASSERT_EQ(d.data().size(), expected.mm.size() * 2);
      for (std::size_t i = 0; i < expected.mm.size(); i += 97) {
        ASSERT_EQ(d.data()[2 * i] | (d.data()[2 * i + 1] << 8), expected.mm[i]) << "pixel " << i;
      }
      ++depths;
    } else if (t == "odom") {
      msg::Odometry o;
      msgs::deserialize(m.payload, o);
      EXPECT_EQ(std::string(o.child_frame_id().c_str()), "robot_base");
      EXPECT_NEAR(o.angular_velocity().z(), 28.65 * std::numbers::pi / 180, 1e-9);
      EXPECT_EQ(o.linear_velocity().x(), 0);
      EXPECT_NEAR(std::hypot(o.pose().position().x(), o.pose().position().y()), 0, 1e-9);
      ++odometry;
    } else if (t == "detections") {
      msg::Detections d;
      msgs::deserialize(m.payload, d);
      const double at = static_cast<double>(d.header().stamp_ns() - origin) / 1e9;
      std::size_t expected = 0;
      for (const auto& p : motion.people(at)) {
        const Eigen::Vector3d centroid(p.xy.x(), p.xy.y(), p.height_m / 2);
        expected += sim::camera_sees(camera, motion.camera_pose(camera, at), centroid) ? 1 : 0;
      }
      // The detections' heights are noisy (3 cm): one message at the edge of the view may differ.
      mismatched += d.items().size() == expected ? 0 : 1;
      (d.items().empty() ? unseen : seen) += 1;
      ++detections;
    }
  }
  EXPECT_GE(depths, 2U);
  EXPECT_GT(odometry, 20U);
  EXPECT_GT(detections, 20U);
  EXPECT_LE(mismatched, 1U);
  EXPECT_GT(seen, 3U) << "person 1 is in view at first";
  EXPECT_GT(unseen, 3U) << "and out of view once the robot has turned";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ptg
