// Contracts of marker-based robot localisation (seed 004). Not built yet.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

constexpr const char* kNotBuilt = "marker fusion is not built yet (issue 9)";

Contract tag_detector() {
  return Contract("marker.tag_detector",
                  "AprilTag 36h11 poses on FullHD images, next to the camera (seed 004)")
      .input("image", "Image", "rgb8 or mono8 image")
      .output("tags", "TagDetections",
              traffic::per_input_message(traffic::kHeaderBytes + 5 * 420, "image"),
              "tag poses in the camera frame, one message per image")
      .param("tag_size_m", 0.08, "m", {0.01, 1}, "black square edge")
      .param("decimate", 2.0, "", {1, 8}, "quad decimation")
      .param("threads", std::int64_t{1}, "", {1, 16}, "detector threads")
      .param("full_scan_every", std::int64_t{10}, "frames", {1, 1000},
             "full-frame search period between region-of-interest searches")
      .not_runnable(kNotBuilt);
}

Contract fusion() {
  return Contract("marker.fusion",
                  "cube of five tags fused over cameras by two Kalman levels (seed 004)")
      .input("tags", "TagDetections", "from every tag detector")
      .optional_input("odometry", "Odometry", "wheel odometry between marker fixes")
      .output("pose", "PoseWithCovariance", traffic::at_param_rate(480, "rate_hz"),
              "robot pose in the world frame")
      .output("transforms", "Transforms",
              traffic::at_param_rate(traffic::kHeaderBytes + 3 * 180, "rate_hz"),
              "world -> cube -> chassis -> robot camera")
      .required_param("cube", ParamKind::kString, "", "cube model file: tag ids and poses")
      .param("rate_hz", 30.0, "Hz", {1, 200}, "output rate")
      .not_runnable(kNotBuilt);
}

}  // namespace

PTG_REGISTER_COMPONENT(tag_detector)
PTG_REGISTER_COMPONENT(fusion)

}  // namespace ptg::component
