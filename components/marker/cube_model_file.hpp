// Cube model files (configs/markers/*.yaml): the tags on the robot's cube, the chassis under it
// and the cameras riding on the chassis. Every problem is reported as file:line:column; YAML
// stays here, outside the plain-C++ core. The format (configs/markers/README.md):
//
//   cube_frame: cube              # default cube
//   chassis_frame: robot_base     # default robot_base
//   tag_size_m: 0.24              # black square edge
//   cube_size_m: 0.30             # needed by tags given by face
//   tags:
//     - { id: 0, face: front }    # front, left, back, right, top
//     - { id: 7, position: [0.1, 0, 0.2], rpy_deg: [0, 0, 90] }   # cube_T_tag
//   chassis: { position: [0, 0, -1.10] }                          # cube_T_chassis
//   cameras:                                                      # chassis_T_camera (optical)
//     - { frame: robot_camera_optical, position: [0.3, 0, 0.45], look_at: [2.3, 0, 0.2] }
#pragma once

#include <filesystem>
#include <string>

#include "components/files/diagnostics.hpp"
#include "components/marker/core/cube_model.hpp"

namespace ptg::marker {

CubeModel load_cube_model(const std::filesystem::path& file, files::Diagnostics& diagnostics);
CubeModel parse_cube_model(const std::string& text, const std::string& file,
                           files::Diagnostics& diagnostics);
// Loads or throws std::runtime_error carrying every diagnostic.
CubeModel load_cube_model_or_throw(const std::filesystem::path& file);

}  // namespace ptg::marker
