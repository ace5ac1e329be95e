// Contracts of the simulator's components (issue 5). Registered so that graphs using them
// validate and plan; the simulator itself is not built yet, so `run` refuses them.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

constexpr const char* kNotBuilt = "the simulator is not built yet (issue 5)";

struct CameraModel {
  double depth_w, depth_h, rgb_w, rgb_h;
};

CameraModel rgbd_model(const Params& p) {
  if (p.text("camera") == "kinect2") return {512, 424, 1920, 1080};
  return {640, 480, 640, 480};
}

constexpr double kHeader = traffic::kHeaderBytes;

Contract sim_rgbd() {
  return Contract("sim.rgbd", "simulated RGB-D camera (Kinect v1 or v2) rendering a scenario")
      .output(
          "depth", "DepthImage",
          [](const Params& p, const InputRates&) {
            const auto m = rgbd_model(p);
            return Traffic{kHeader + m.depth_w * m.depth_h * 2, p.number("fps")};
          },
          "16UC1 depth in millimetres")
      .output(
          "rgb", "Image",
          [](const Params& p, const InputRates&) {
            const auto m = rgbd_model(p);
            return Traffic{kHeader + m.rgb_w * m.rgb_h * 3, p.number("fps")};
          },
          "rgb8 colour image")
      .output(
          "cloud", "PointCloud",
          [](const Params& p, const InputRates&) {
            const auto m = rgbd_model(p);
            return Traffic{kHeader + m.depth_w * m.depth_h * 15, p.number("fps")};
          },
          "organized cloud in the camera frame, xyz + rgb")
      .output("camera_info", "CameraInfo", traffic::at_param_rate(400, "fps"), "intrinsics")
      .param("camera", std::string("kinect1"), {"kinect1", "kinect2"}, "device model simulated")
      .param("fps", 30.0, "Hz", {1, 60}, "frame rate")
      .required_param("scenario", ParamKind::kString, "", "scenario file (configs/scenarios/)")
      .param("seed", std::int64_t{0}, "", {0, 4294967295.0}, "noise seed")
      .not_runnable(kNotBuilt);
}

Contract sim_tof() {
  return Contract("sim.tof", "simulated time-of-flight camera (PMD/Mesa class), depth + amplitude")
      .output(
          "frame", "ToFFrame",
          [](const Params& p, const InputRates&) {
            const bool p100 = p.text("camera") == "tof_p100";
            const double pixels = p100 ? 160.0 * 120.0 : 64.0 * 48.0;
            return Traffic{kHeader + pixels * (4 + 2 + 12), p.number("fps")};
          },
          "depth, amplitude and organized points")
      .param("camera", std::string("tof_p100"), {"tof_p100", "pmd_s3"},
             "tof_p100: 160x120 up to 160 fps; pmd_s3: 64x48")
      .param("fps", 40.0, "Hz", {1, 160}, "frame rate")
      .required_param("scenario", ParamKind::kString, "", "scenario file (configs/scenarios/)")
      .param("seed", std::int64_t{0}, "", {0, 4294967295.0}, "noise seed")
      .not_runnable(kNotBuilt);
}

Contract sim_rgb() {
  return Contract("sim.rgb", "simulated colour camera, FullHD by default, with AprilTag textures")
      .output("image", "Image", traffic::image("width", "height", 3, "fps"), "rgb8 image")
      .output("camera_info", "CameraInfo", traffic::at_param_rate(400, "fps"), "intrinsics")
      .param("width", std::int64_t{1920}, "px", {64, 4096}, "image width")
      .param("height", std::int64_t{1080}, "px", {48, 4096}, "image height")
      .param("fps", 30.0, "Hz", {1, 120}, "frame rate")
      .required_param("scenario", ParamKind::kString, "", "scenario file (configs/scenarios/)")
      .not_runnable(kNotBuilt);
}

Contract sim_truth() {
  return Contract("sim.truth", "ground truth of a scenario: people, robot, delayed human clouds")
      .output(
          "truth", "GroundTruth",
          [](const Params& p, const InputRates&) {
            return Traffic{kHeader + 64.0 * static_cast<double>(p.integer("max_people")),
                           p.number("rate_hz")};
          },
          "positions, ids and velocities of people; the robot pose")
      .output(
          "human_clouds", "HumanClouds",
          [](const Params& p, const InputRates&) {
            return Traffic{kHeader + static_cast<double>(p.integer("max_people")) * 2000 * 12,
                           p.number("rate_hz")};
          },
          "each person's downsampled cloud, `delay_s` late: the ToF propagator's ground truth")
      .param("rate_hz", 30.0, "Hz", {1, 200}, "output rate")
      .param("delay_s", 1.0, "s", {0, 10}, "delay of human_clouds")
      .param("max_people", std::int64_t{8}, "", {1, 16}, "people in the scenario, for sizing")
      .required_param("scenario", ParamKind::kString, "", "scenario file (configs/scenarios/)")
      .not_runnable(kNotBuilt);
}

Contract sim_detections() {
  return Contract("sim.detections",
                  "ground truth turned into detections with noise, misses and false positives")
      .input("truth", "GroundTruth", "from sim.truth")
      .output("detections", "Detections", traffic::per_input_message(kHeader + 8 * 96, "truth"),
              "noisy detections in the world frame")
      .param("noise_m", 0.05, "m", {0, 1}, "standard deviation of position noise")
      .param("miss_rate", 0.05, "", {0, 1}, "probability that a person is not detected")
      .param("false_positives", 0.1, "1/frame", {0, 10}, "mean false detections per frame")
      .param("seed", std::int64_t{0}, "", {0, 4294967295.0}, "noise seed")
      .not_runnable(kNotBuilt);
}

}  // namespace

PTG_REGISTER_COMPONENT(sim_rgbd)
PTG_REGISTER_COMPONENT(sim_tof)
PTG_REGISTER_COMPONENT(sim_rgb)
PTG_REGISTER_COMPONENT(sim_truth)
PTG_REGISTER_COMPONENT(sim_detections)

}  // namespace ptg::component
