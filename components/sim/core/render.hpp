// Ray casting of a scenario into one camera: per pixel the range to the nearest surface, what it
// is (a label), the cosine of incidence and the surface colour. The static room (walls, floor,
// boxes, arm) is cast once per camera and cached; each frame casts only the moving bodies,
// inside their bounding rectangles on the image, which is what makes 640x480 take milliseconds.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "components/sim/core/motion.hpp"
#include "components/sim/core/scenario.hpp"

namespace ptg::sim {

// What a pixel sees. People carry their id (1..999), so masks come straight from the labels.
namespace label {
inline constexpr std::uint16_t kNothing = 0;
inline constexpr std::uint16_t kRoom = 1000;  // floor, walls, ceiling
inline constexpr std::uint16_t kRobot = 1001;
inline constexpr std::uint16_t kMarker = 1002;
inline constexpr std::uint16_t kArm = 1003;
inline constexpr std::uint16_t kFirstBox = 1100;
inline bool is_person(std::uint16_t l) {
  return l >= 1 && l <= 999;
}
}  // namespace label

// The moving things at one instant.
struct DynamicScene {
  std::vector<PersonState> people;
  std::optional<RobotState> robot;
};
DynamicScene dynamic_scene(const Motion& motion, double t);

struct RenderOptions {
  bool colour = false;     // fill `colour` (rgb cameras)
  bool incidence = false;  // fill `cos_incidence` (ToF amplitude, Kinect dropouts)
};

struct RenderedView {
  int width = 0;
  int height = 0;
  std::vector<float> range;           // m along the ray; +inf where nothing is hit
  std::vector<float> z;               // m along the optical axis (range * ray z); NaN: nothing
  std::vector<std::uint16_t> labels;  // label:: values or a person id
  std::vector<float> cos_incidence;   // |n . ray|, when RenderOptions::incidence
  std::vector<float> reflectivity;    // near-infrared albedo, when RenderOptions::incidence
  std::vector<std::uint8_t> colour;   // rgb8 shaded albedo, when RenderOptions::colour
  // Where the last render drew moving bodies (one rectangle per body: u0, v0, u1, v1 inclusive)
  // and for which view: the next render of the same view restores only these from the static
  // cache.
  std::vector<std::array<int, 4>> dirty;
  // A weak reference, not an address: a new view built where a dead one was is not taken for it.
  std::weak_ptr<const void> rendered_by;
  std::size_t size() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
};

class View {
 public:
  // Casts the static scene once. `world_T_camera` is the optical frame's pose.
  View(const Scenario& scenario, const Intrinsics& intrinsics,
       const Eigen::Isometry3d& world_T_camera, RenderOptions options);

  // The static cache with the moving bodies cast over it.
  void render(const DynamicScene& scene, RenderedView& out) const;
  // A camera that moves (on the robot): the static scene cast again from the new pose, once per
  // pose; the next render then starts from the whole new cache. A pose equal to the current one
  // costs nothing. Fixed cameras never call it, so their frames cost what they did.
  void move_to(const Eigen::Isometry3d& world_T_camera);

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const Eigen::Isometry3d& pose() const { return world_T_camera_; }
  // The world point a pixel sees at range r (for tests and clouds).
  Eigen::Vector3d point(int u, int v, double range) const;
  // Pixel coordinates of a world point, or nullopt behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;

 private:
  Intrinsics intrinsics_;
  Eigen::Isometry3d world_T_camera_;
  RenderOptions options_;
  std::vector<Eigen::Vector3f> rays_;  // unit, world frame, one per pixel
  // The same in the camera frame, kept once the view has moved (a camera on the robot): each new
  // pose then only rotates them.
  std::vector<Eigen::Vector3f> camera_rays_;
  std::vector<float> ray_z_;  // the ray's optical-axis component (range -> z)
  // 8x8 pixel blocks: the ray through each block's centre and the tangent of the cone around it
  // that holds every ray of the block, for rejecting a body part 64 pixels at a time.
  std::vector<Eigen::Vector3f> block_rays_;
  std::vector<Eigen::Vector3d> block_axes_;  // the same rays in the camera frame
  std::vector<float> block_tan_;
  int blocks_x_ = 0;
  RenderedView background_;
  std::shared_ptr<const Scenario> scenario_;  // materials of the moving bodies
  // See rendered_by; replaced when the static cache is cast again from a new pose.
  std::shared_ptr<const int> identity_ = std::make_shared<const int>(0);
  std::array<std::vector<std::uint8_t>, 5> tag_textures_;  // tag36h11 bit images, row major
  int tag_texture_width_ = 0;
  double tag_fraction_ = 0.8;  // tag_size / cube_size

  void cast_static();  // rays_, block_rays_ and background_ from world_T_camera_
};

}  // namespace ptg::sim
