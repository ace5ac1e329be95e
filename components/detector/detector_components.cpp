// Contracts of the people detectors (issue 7), which run on the host of their camera and send
// only Detections. Registered for validation and planning; the algorithms are not built yet.
#include "components/api/registry.hpp"

namespace ptg::component {
namespace {

constexpr const char* kNotBuilt = "the detector is not built yet (issue 7)";
// Header + camera name + up to 16 detections of 3 points and 4 floats.
constexpr double kDetectionsBytes = traffic::kHeaderBytes + 16 * 96;

Contract ground_based() {
  return Contract("detector.ground_based",
                  "people on a ground plane from an organized cloud (seed 004, OpenPTrack)")
      .input("cloud", "PointCloud", "organized cloud in the camera frame")
      .optional_input("rgb", "Image", "for the HOG + SVM confidence")
      .output("detections", "Detections", traffic::per_input_message(kDetectionsBytes, "cloud"),
              "people in the world frame, one message per cloud")
      .param("voxel_m", 0.06, "m", {0.01, 0.5}, "voxel grid size")
      .param("min_height_m", 1.0, "m", {0.3, 2.5}, "shortest person")
      .param("max_height_m", 2.3, "m", {0.5, 3.0}, "tallest person")
      .param("min_confidence", -1.5, "", {-10, 10}, "HOG + SVM threshold")
      .param("ground", std::string("auto"), {"auto", "config"},
             "estimate the ground plane, or take it from the calibration")
      .not_runnable(kNotBuilt);
}

Contract topview_heads() {
  return Contract("detector.topview_heads",
                  "heads seen from a ceiling depth camera, for doorway counting (seed 003)")
      .input("depth", "DepthImage", "top-view depth image")
      .output("detections", "Detections", traffic::per_input_message(kDetectionsBytes, "depth"),
              "heads in the world frame, one message per frame")
      .param("h_m", 0.15, "m", {0.02, 0.5}, "h-maxima height")
      .param("min_height_m", 1.0, "m", {0.3, 2.5}, "height threshold above the floor")
      .param("min_area_px", std::int64_t{150}, "px", {1, 100000}, "smallest head region at 320x240")
      .not_runnable(kNotBuilt);
}

Contract users() {
  return Contract("detector.users",
                  "per-user clouds by background subtraction, centroid on the floor (seed 001)")
      .input("depth", "DepthImage", "depth image")
      .output("detections", "Detections", traffic::per_input_message(kDetectionsBytes, "depth"),
              "users' floor positions in the world frame")
      .output("users", "HumanClouds",
              traffic::per_input_message(traffic::kHeaderBytes + 4 * 2000 * 12, "depth"),
              "each user's downsampled cloud in the world frame")
      .param("erosion_px", std::int64_t{2}, "px", {0, 10}, "rectangular erosion kernel")
      .param("outlier_k", std::int64_t{50}, "", {1, 500}, "statistical outlier removal neighbours")
      .param("outlier_alpha", 1.0, "", {0.1, 10}, "standard deviations kept")
      .not_runnable(kNotBuilt);
}

}  // namespace

PTG_REGISTER_COMPONENT(ground_based)
PTG_REGISTER_COMPONENT(topview_heads)
PTG_REGISTER_COMPONENT(users)

}  // namespace ptg::component
