#include "components/sim/core/camera_sim.hpp"

#include <cmath>
#include <stdexcept>

namespace ptg::sim {

namespace {
const Camera& find_camera(const Scenario& s, const std::string& name) {
  if (const auto* c = s.camera(name)) return *c;
  std::string names;
  for (const auto& c : s.cameras) names += (names.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument(s.file.string() + ": no camera '" + name + "' (the scenario has " +
                              (names.empty() ? std::string("none") : names) + ")");
}
}  // namespace

CameraSimulator::CameraSimulator(const Scenario& scenario, const std::string& camera_name)
    : camera_(find_camera(scenario, camera_name)),
      motion_(scenario),
      noise_(scenario.seed * 1315423911ULL + camera_.seed * 2654435761ULL + 7) {
  if (on_robot() && !scenario.robot) {
    throw std::invalid_argument("camera '" + camera_.name +
                                "' is mounted on the robot, but the scenario has no robot");
  }
  if (camera_.depth.width > 0) {
    depth_view_.emplace(scenario, camera_.depth, camera_.pose, RenderOptions{false, true});
  }
  if (camera_.rgb.width > 0) {
    colour_view_.emplace(scenario, camera_.rgb, camera_.pose, RenderOptions{true, false});
  }
}

DynamicScene CameraSimulator::scene_for(View& view, double t) const {
  auto scene = dynamic_scene(motion_, t);
  if (on_robot() && scene.robot) {
    view.move_to(scene.robot->base * camera_.base_T_camera);
    scene.robot.reset();
  }
  return scene;
}

bool CameraSimulator::is_tof() const {
  return camera_.model == CameraModel::kTofP100 || camera_.model == CameraModel::kPmdS3;
}

std::uint64_t CameraSimulator::frame_at(double t) const {
  return static_cast<std::uint64_t>(std::floor(std::max(0.0, t) * camera_.fps + 1e-9));
}
double CameraSimulator::frame_time(std::uint64_t frame) const {
  return static_cast<double>(frame) / camera_.fps;
}

DepthMillimetres CameraSimulator::depth(double t) {
  if (!depth_view_) throw std::logic_error(camera_.name + " has no depth sensor");
  depth_view_->render(scene_for(*depth_view_, t), depth_rendering_);
  const auto f = frame_at(t);
  return camera_.model == CameraModel::kKinect2
             ? kinect2_depth(depth_rendering_, camera_, noise_, f)
             : kinect1_depth(depth_rendering_, camera_, noise_, f);
}

TofImage CameraSimulator::tof(double t) {
  if (!depth_view_) throw std::logic_error(camera_.name + " has no depth sensor");
  depth_view_->render(scene_for(*depth_view_, t), depth_rendering_);
  return tof_image(depth_rendering_, camera_, noise_, frame_at(t));
}

std::vector<std::uint8_t> CameraSimulator::colour(double t) {
  if (!colour_view_) throw std::logic_error(camera_.name + " has no colour sensor");
  colour_view_->render(scene_for(*colour_view_, t), colour_rendering_);
  return colour_image(colour_rendering_, camera_, noise_, frame_at(t));
}

}  // namespace ptg::sim
