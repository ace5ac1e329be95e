// What a transform lookup answers (DESIGN section 6): the rigid transform taking points from
// one frame's coordinates into another's at a given stamp, or why there is none.
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <variant>

namespace ptg::component {

struct TransformError {
  std::string message;  // names the frames, and for a stamp the buffered window
};

// target_T_source, or the error.
using TransformResult = std::variant<Eigen::Isometry3d, TransformError>;

}  // namespace ptg::component
