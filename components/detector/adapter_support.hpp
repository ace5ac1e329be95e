// What the people detectors' adapters share: their Detections message (the world-frame copy of
// a core's people), the floor seen from a camera, the exclusion boxes, a core config's check.
// Included by the detector adapters only.
#pragma once

#include <Eigen/Geometry>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/api/component.hpp"
#include "components/detector/core/person_detection.hpp"
#include "idl/fastdds/perception.h"

namespace ptg::component::detector_support {

// Header + camera name + up to 16 detections of 3 points and 4 floats.
inline constexpr double kDetectionsBytes = traffic::kHeaderBytes + 16 * 96;

inline void set(msg::Vector3& v, const Eigen::Vector3d& p) {
  v.x(p.x());
  v.y(p.y());
  v.z(p.z());
}

// "x0 y0 z0 x1 y1 z1; ..." in the detections' frame.
inline std::vector<Eigen::AlignedBox3d> parse_boxes(const std::string& text) {
  std::vector<Eigen::AlignedBox3d> boxes;
  std::istringstream all(text);
  std::string one;
  while (std::getline(all, one, ';')) {
    if (one.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream in(one);
    Eigen::Vector3d a, b;
    if (!(in >> a.x() >> a.y() >> a.z() >> b.x() >> b.y() >> b.z()) || !(in >> std::ws).eof()) {
      throw std::invalid_argument(
          "param exclude: expected boxes 'x0 y0 z0 x1 y1 z1' (m, in "
          "the detections' frame) separated by ';', got '" +
          one + "'");
    }
    boxes.emplace_back(a.cwiseMin(b), a.cwiseMax(b));
  }
  return boxes;
}

// The world's floor (z = 0) seen from the camera: n = R^T e_z, d = the camera's height.
inline detection::GroundPlane floor_of(const Eigen::Isometry3d& world_T_camera) {
  return {world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ(),
          world_T_camera.translation().z()};
}

// A camera frame's people as Detections in `frame` (world_T_camera: the pose at the stamp).
inline msg::Detections detections_message(TimeNs stamp, const std::string& frame,
                                          const std::string& camera,
                                          const std::vector<detection::PersonDetection>& people,
                                          const Eigen::Isometry3d& world_T_camera) {
  msg::Detections out;
  out.header().stamp_ns(stamp);
  msgs::set_frame_id(out, frame);
  out.camera(camera.substr(0, msgs::kMaxNameLength));
  std::uint32_t index = 0;
  for (const auto& p : people) {
    msg::Detection d;
    d.index(index++);
    set(d.centroid(), world_T_camera * p.centroid);
    set(d.bottom(), world_T_camera * p.bottom);
    set(d.top(), world_T_camera * p.top);
    d.height_m(static_cast<float>(p.height_m));
    d.width_m(static_cast<float>(p.width_m));
    d.confidence(static_cast<float>(p.confidence));
    d.distance_m(static_cast<float>(p.distance_m));
    out.items().push_back(d);
  }
  return out;
}

// A core's config, refused with its first problem.
template <class Config>
const Config& checked(const Config& c) {
  if (const auto problems = c.problems(); !problems.empty()) {
    throw std::invalid_argument("params: " + problems.front());
  }
  return c;
}

inline constexpr Out<msg::Detections> kDetections{"detections"};

}  // namespace ptg::component::detector_support
