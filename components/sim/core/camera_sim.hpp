// One simulated camera of a scenario: its views (depth and colour), its noise, and the frames it
// makes at any scenario time. What the sim.* components and `ptsim render` share.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "components/sim/core/motion.hpp"
#include "components/sim/core/render.hpp"
#include "components/sim/core/sensors.hpp"

namespace ptg::sim {

class CameraSimulator {
 public:
  // Throws std::invalid_argument when the scenario has no camera of that name.
  CameraSimulator(const Scenario& scenario, const std::string& camera_name);

  const Camera& camera() const { return camera_; }
  const Motion& motion() const { return motion_; }
  bool has_depth() const { return depth_view_.has_value(); }
  bool has_colour() const { return colour_view_.has_value(); }
  bool is_tof() const;

  // The frame whose exposure contains scenario time t, and that frame's own time.
  std::uint64_t frame_at(double t) const;
  double frame_time(std::uint64_t frame) const;

  // Frames at scenario time t (the noise is that of frame_at(t)). The ideal rendering behind the
  // last depth-like frame stays available: its labels are the ground-truth masks.
  DepthMillimetres depth(double t);
  TofImage tof(double t);
  std::vector<std::uint8_t> colour(double t);
  const RenderedView& last_depth_rendering() const { return depth_rendering_; }
  const RenderedView& last_colour_rendering() const { return colour_rendering_; }
  // The views' poses are those of the last frame (a camera on the robot moves with it).
  const View& depth_view() const { return *depth_view_; }
  const View& colour_view() const { return *colour_view_; }
  bool on_robot() const { return camera_.mount == Mount::kRobot; }

 private:
  // The moving bodies at t; for a camera on the robot the view is moved to its pose at t first,
  // and the robot it rides is left out (a real camera is mounted outside the body, and the
  // simulated one would see its own base and mast).
  DynamicScene scene_for(View& view, double t) const;

  Camera camera_;
  Motion motion_;
  std::optional<View> depth_view_;
  std::optional<View> colour_view_;
  NoiseTable noise_;
  RenderedView depth_rendering_;
  RenderedView colour_rendering_;
};

}  // namespace ptg::sim
