#include "components/marker/core/cube_model.hpp"

#include <cmath>
#include <numbers>
#include <set>

namespace ptg::marker {
namespace {

Eigen::Isometry3d tag_pose(const Eigen::Vector3d& right, const Eigen::Vector3d& up,
                           const Eigen::Vector3d& centre) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = up;
  pose.linear().col(2) = right.cross(up);
  pose.translation() = centre;
  return pose;
}

bool is_rotation(const Eigen::Matrix3d& r) {
  return r.allFinite() && (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         std::abs(r.determinant() - 1) < 1e-6;
}

}  // namespace

bool is_rigid(const Eigen::Isometry3d& pose) {
  return is_rotation(pose.linear()) && pose.translation().allFinite();
}

std::optional<Face> face_from_name(std::string_view name) {
  if (name == "front") return Face::kFront;
  if (name == "left") return Face::kLeft;
  if (name == "back") return Face::kBack;
  if (name == "right") return Face::kRight;
  if (name == "top") return Face::kTop;
  return std::nullopt;
}

std::string_view face_name(Face face) {
  switch (face) {
    case Face::kFront:
      return "front";
    case Face::kLeft:
      return "left";
    case Face::kBack:
      return "back";
    case Face::kRight:
      return "right";
    case Face::kTop:
      return "top";
  }
  return "?";
}

Eigen::Isometry3d face_pose(Face face, double cube_size_m) {
  const double h = cube_size_m / 2;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  switch (face) {
    case Face::kFront:
      return tag_pose(y, z, h * x);
    case Face::kLeft:
      return tag_pose(-x, z, h * y);
    case Face::kBack:
      return tag_pose(-y, z, -h * x);
    case Face::kRight:
      return tag_pose(x, z, -h * y);
    case Face::kTop:
      return tag_pose(-y, x, h * z);
  }
  return Eigen::Isometry3d::Identity();
}

const CubeTag* CubeModel::tag(int id) const {
  for (const auto& t : tags) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

std::vector<std::string> CubeModel::problems() const {
  std::vector<std::string> out;
  if (cube_frame.empty()) out.emplace_back("cube_frame: empty");
  if (chassis_frame.empty()) out.emplace_back("chassis_frame: empty");
  if (!cube_frame.empty() && cube_frame == chassis_frame) {
    out.push_back("chassis_frame: '" + chassis_frame + "' is the cube_frame too");
  }
  if (!(tag_size_m > 0 && tag_size_m < 5)) {
    out.push_back("tag_size_m: " + std::to_string(tag_size_m) + ", expected in (0, 5) m");
  }
  if (tags.empty()) out.emplace_back("tags: none, expected at least one");
  std::set<int> ids;
  for (const auto& t : tags) {
    if (!ids.insert(t.id).second) out.push_back("tags: id " + std::to_string(t.id) + " twice");
    if (!is_rigid(t.cube_T_tag)) {
      out.push_back("tags: id " + std::to_string(t.id) + ": not a rigid pose");
    }
  }
  if (!is_rigid(cube_T_chassis)) out.emplace_back("chassis: not a rigid pose");
  std::set<std::string> frames{cube_frame, chassis_frame};
  for (const auto& c : cameras) {
    if (c.frame.empty())
      out.emplace_back("cameras: a camera without a frame");
    else if (!frames.insert(c.frame).second) {
      out.push_back("cameras: frame '" + c.frame + "' is used twice");
    }
    if (!is_rigid(c.chassis_T_camera)) {
      out.push_back("cameras: '" + c.frame + "': not a rigid pose");
    }
  }
  return out;
}

std::optional<Eigen::Isometry3d> optical_look_at(const Eigen::Vector3d& position,
                                                 const Eigen::Vector3d& target,
                                                 const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = target - position;
  if (!forward.allFinite() || forward.norm() < 1e-9 || up.norm() < 1e-9) return std::nullopt;
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = z.cross(up.normalized());
  if (x.norm() < 1e-6) return std::nullopt;  // looking straight along `up`
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x.normalized();
  pose.linear().col(2) = z;
  pose.linear().col(1) = z.cross(pose.linear().col(0));
  pose.translation() = position;
  return pose;
}

Eigen::Matrix3d rotation_from_rpy_deg(double roll, double pitch, double yaw) {
  constexpr double kRad = std::numbers::pi / 180;
  return (Eigen::AngleAxisd(yaw * kRad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch * kRad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll * kRad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace ptg::marker
