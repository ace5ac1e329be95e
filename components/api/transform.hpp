// What a transform lookup answers (DESIGN section 6): the rigid transform taking points from
// one frame's coordinates into another's at a given stamp, or why there is none.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <variant>

namespace ptg::component {

struct TransformError {
  std::string message;  // names the frames, and for a stamp the buffered window
};

// Asked as the stamp of a lookup: each dynamic edge's newest sample, whatever its stamp. Only for
// showing what that costs (seed 004 figures 26-28: tracks drag while the robot turns); a
// detection is otherwise always transformed at its own stamp.
inline constexpr std::int64_t kLatestTransform = INT64_MAX;

// target_T_source, or the error.
using TransformResult = std::variant<Eigen::Isometry3d, TransformError>;

}  // namespace ptg::component
