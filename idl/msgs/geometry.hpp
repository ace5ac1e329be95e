// Pose3D / Transform <-> Eigen. Include only where poses are converted (Eigen/Geometry is heavy).
#pragma once

#include <Eigen/Geometry>

#include "idl/fastdds/common.h"
#include "idl/fastdds/perception.h"

namespace ptg::msgs {

namespace detail {
// The IDL's point and quaternion (Pose3D's position/orientation, Transform's
// translation/rotation) as an isometry. The quaternion is normalised: a message's rounding never
// makes a non-rigid transform.
template <class Point, class Quaternion>
Eigen::Isometry3d isometry_of(const Point& p, const Quaternion& q) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
  return out;
}
}  // namespace detail

inline Eigen::Isometry3d to_isometry(const msg::Pose3D& pose) {
  return detail::isometry_of(pose.position(), pose.orientation());
}

// parent_T_child of a Transform.
inline Eigen::Isometry3d to_isometry(const msg::Transform& t) {
  return detail::isometry_of(t.translation(), t.rotation());
}

inline void set_pose(msg::Pose3D& out, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  out.position().x(pose.translation().x());
  out.position().y(pose.translation().y());
  out.position().z(pose.translation().z());
  out.orientation().x(q.x());
  out.orientation().y(q.y());
  out.orientation().z(q.z());
  out.orientation().w(q.w());
}

// parent_T_child of a Transform.
inline msg::Transform transform_message(std::int64_t stamp_ns, std::string_view parent,
                                        std::string_view child, const Eigen::Isometry3d& pose,
                                        bool is_static) {
  msg::Transform t;
  t.header().stamp_ns(stamp_ns);
  t.header().frame_id(std::string(parent));
  t.child_frame_id(std::string(child));
  const Eigen::Quaterniond q(pose.linear());
  t.translation().x(pose.translation().x());
  t.translation().y(pose.translation().y());
  t.translation().z(pose.translation().z());
  t.rotation().x(q.x());
  t.rotation().y(q.y());
  t.rotation().z(q.z());
  t.rotation().w(q.w());
  t.is_static(is_static);
  return t;
}

}  // namespace ptg::msgs
