// An OpenNI2 device (Kinect v1, Asus Xtion, PrimeSense) or an .oni recording, read frame by frame
// into messages. OpenNI's headers stay in openni2_camera.cpp.
//
// Built against Debian's libopenni2; tested here without hardware: opening fails with a clear
// error when no device is attached or the .oni file is missing or not a recording (see
// tests/components/openni2_test.cpp). Frames from a real device or recording are not tested.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "idl/fastdds/sensors.h"

namespace ptg::source {

struct OpenNiFrames {
  std::shared_ptr<msg::DepthImage> depth;  // 16UC1 mm
  std::shared_ptr<msg::Image> colour;      // rgb8, when the colour stream is open
};

class OpenNi2Camera {
 public:
  // `uri`: "" for the first device, a device URI, or an .oni file. Throws std::runtime_error
  // with OpenNI's own reason and what to check.
  OpenNi2Camera(const std::string& uri, bool colour, bool registration);
  ~OpenNi2Camera();
  OpenNi2Camera(const OpenNi2Camera&) = delete;
  OpenNi2Camera& operator=(const OpenNi2Camera&) = delete;

  // The newest frames, waiting at most `timeout`; nullopt when none arrived.
  std::optional<OpenNiFrames> read(std::chrono::milliseconds timeout);
  msg::CameraInfo camera_info() const;
  double fps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptg::source
