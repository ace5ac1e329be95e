// The robot's marker (seed 004 section 2.3): a cube with an AprilTag on each of five faces,
// mounted on the robot's chassis, possibly with cameras on the chassis. Plain C++ and Eigen:
// the YAML file reader is components/marker/cube_model_file.hpp.
//
// Frames: the cube frame has its origin at the cube's centre, x the robot's forward, z up. A tag
// frame has its origin at the tag's centre, x right and y up as the tag is printed, z out of the
// tag towards a viewer (the tag detector's and OpenCV's IPPE_SQUARE convention).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ptg::marker {

// The faces the simulator (components/sim/core/render.cpp) and seed 004's cube carry tags on,
// seen from outside: the sides upright (tag up = cube +z), the top with its up towards the
// robot's front (+x).
enum class Face { kFront, kLeft, kBack, kRight, kTop };

std::optional<Face> face_from_name(std::string_view name);  // front, left, back, right, top
std::string_view face_name(Face face);
// cube_T_tag of a tag centred on `face` of a cube of edge `cube_size_m`.
Eigen::Isometry3d face_pose(Face face, double cube_size_m);

struct CubeTag {
  int id = 0;
  Eigen::Isometry3d cube_T_tag = Eigen::Isometry3d::Identity();
};

// A camera riding on the robot, registered into the camera network through the cube.
struct MountedCamera {
  std::string frame;  // its optical frame, e.g. robot_camera_optical
  Eigen::Isometry3d chassis_T_camera = Eigen::Isometry3d::Identity();
};

struct CubeModel {
  std::string cube_frame = "cube";
  std::string chassis_frame = "robot_base";
  double tag_size_m = 0.24;  // black square edge, what the tag detectors must be given
  std::vector<CubeTag> tags;
  Eigen::Isometry3d cube_T_chassis = Eigen::Isometry3d::Identity();
  std::vector<MountedCamera> cameras;

  const CubeTag* tag(int id) const;  // nullptr: not on this cube
  // One line per problem (no tags, duplicate ids, bad tag size, a rotation that is not one,
  // frame names empty or repeated); empty when the model is usable.
  std::vector<std::string> problems() const;
};

// The optical frame (x right, y down, z forward) at `position` looking at `target`, with `up`
// (in the same frame) pointing up in the image. Nullopt when the directions are degenerate.
std::optional<Eigen::Isometry3d> optical_look_at(
    const Eigen::Vector3d& position, const Eigen::Vector3d& target,
    const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// A rotation (orthonormal, determinant 1, within 1e-6) and a finite translation: what a pose
// read from a file or a message must be before it is used.
bool is_rigid(const Eigen::Isometry3d& pose);

// R = Rz(yaw) Ry(pitch) Rx(roll), angles in degrees (the usual robotics roll-pitch-yaw).
Eigen::Matrix3d rotation_from_rpy_deg(double roll, double pitch, double yaw);

}  // namespace ptg::marker
