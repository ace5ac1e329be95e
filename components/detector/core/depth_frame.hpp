// One depth image in metres with its intrinsics: the input of the depth-image detectors
// (top-view heads, per-user segmentation).
#pragma once

#include <vector>

namespace ptg::detection {

// One depth image. Pixel (u, v) is metres[v * width + u], the depth along the optical axis z in
// metres; NaN, infinite or <= 0 marks a pixel without a measurement. Pinhole intrinsics (pixels)
// of this resolution: the point is ((u - cx) z / fx, (v - cy) z / fy, z) in the camera's optical
// frame (x right, y down, z forward). Seed 003 eq. 2.4 has the opposite signs for X and Y
// because its frame differs; the optical frame is the one the rest of ptgraph uses.
struct DepthFrame {
  int width = 0;
  int height = 0;
  std::vector<float> metres;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

}  // namespace ptg::detection
