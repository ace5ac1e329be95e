// A top-down map of a scenario as SVG: the room and its boxes, each camera with the part of the
// floor it sees, everyone's path with start and direction, the robot's path. The picture to look
// at before running anything (`ptsim preview`).
#pragma once

#include <string>

#include "components/sim/core/scenario.hpp"

namespace ptg::sim {

std::string preview_svg(const Scenario& scenario);

}  // namespace ptg::sim
