#include "components/sim/core/scenario.hpp"

#include <array>

namespace ptg::sim {

namespace {

struct ModelName {
  CameraModel model;
  const char* name;
};
constexpr std::array<ModelName, 5> kModels{{{CameraModel::kKinect1, "kinect1"},
                                            {CameraModel::kKinect2, "kinect2"},
                                            {CameraModel::kTofP100, "tof_p100"},
                                            {CameraModel::kPmdS3, "pmd_s3"},
                                            {CameraModel::kRgbFullHd, "rgb_fullhd"}}};

}  // namespace

std::vector<std::string> model_names() {
  std::vector<std::string> out;
  out.reserve(kModels.size());
  for (const auto& m : kModels) out.emplace_back(m.name);
  return out;
}

const char* model_name(CameraModel model) {
  for (const auto& m : kModels) {
    if (m.model == model) return m.name;
  }
  return "?";
}

std::optional<CameraModel> parse_model(const std::string& name) {
  for (const auto& m : kModels) {
    if (name == m.name) return m.model;
  }
  return std::nullopt;
}

ModelDefaults model_defaults(CameraModel model) {
  ModelDefaults d;
  switch (model) {
    case CameraModel::kKinect1:
      // OpenNI's registered depth and colour: both at the colour camera's intrinsics (the
      // values PCL's five_people.pcd was taken with).
      d.depth = {640, 480, 525, 525, 319.5, 239.5};
      d.rgb = d.depth;
      // OpenNI delivers depth to about 8 m (raw disparity 1048); 0.8-4 m is the accurate part.
      d.min_range_m = 0.5;
      d.max_range_m = 8.0;
      break;
    case CameraModel::kKinect2:
      d.depth = {512, 424, 365.5, 365.5, 255.5, 211.5};
      d.rgb = {1920, 1080, 1081.4, 1081.4, 959.5, 539.5};
      d.min_range_m = 0.5;
      d.max_range_m = 8.0;  // 4.5 m is the specified range; the device returns depth to 8 m
      d.latency_s = 0.05;
      break;
    case CameraModel::kTofP100:
      d.depth = {160, 120, 91.2, 91.2, 78.6, 59.8};
      d.fps = 40;
      d.max_fps = 160;
      d.min_range_m = 0.1;
      d.max_range_m = 7.5;  // unambiguous range at 20 MHz modulation
      d.latency_s = 0.01;
      break;
    case CameraModel::kPmdS3:
      // 64x48 over a 40 x 30 degree field of view.
      d.depth = {64, 48, 87.9, 89.6, 31.5, 23.5};
      d.fps = 20;
      d.max_fps = 40;
      d.min_range_m = 0.2;
      d.max_range_m = 7.5;
      d.latency_s = 0.02;
      break;
    case CameraModel::kRgbFullHd:
      d.rgb = {1920, 1080, 1400, 1400, 959.5, 539.5};
      d.max_fps = 60;
      d.min_range_m = 0.1;
      d.max_range_m = 50;
      d.latency_s = 0.04;
      break;
  }
  return d;
}

const Camera* Scenario::camera(const std::string& camera_name) const {
  for (const auto& c : cameras) {
    if (c.name == camera_name) return &c;
  }
  return nullptr;
}

}  // namespace ptg::sim
