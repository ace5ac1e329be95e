// A top-down map of a scenario as SVG: the room and its boxes, each camera with the part of the
// floor it sees, everyone's path with start and direction, the robot's path. The picture to look
// at before running anything (`ptsim preview`).
#pragma once

#include <string>

#include "components/sim/core/scenario.hpp"

namespace ptg::sim {

// A line drawn over the map: a person's recorded track, a tracker's output.
struct Trail {
  std::string label;  // legend text
  Rgb colour{0, 0, 0};
  bool dashed = false;
  std::vector<Eigen::Vector2d> points;  // world x, y in metres
};

// The colours of people on the maps, one per index, repeating after 8.
Rgb palette_colour(std::size_t index);

// With `trails`, the recorded lines replace the planned paths (the room, boxes, cameras stay).
std::string preview_svg(const Scenario& scenario, const std::vector<Trail>& trails = {});

// The same top view as an rgb8 image (for PNG files), `pixels_per_m` to the metre.
struct TopImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};
TopImage preview_image(const Scenario& scenario, const std::vector<Trail>& trails,
                       double pixels_per_m = 90);

}  // namespace ptg::sim
