// Calibration files: the static transforms of a rig (camera extrinsics), named by a graph's
// frames.calibration. YAML:
//
//   transforms:
//     - parent: world
//       child: kinect1
//       translation: [1.20, -0.40, 2.60]        # m, child origin in parent coordinates
//       rotation: [0.0, 0.7071, 0.0, 0.7071]    # unit quaternion x y z w ...
//     - { parent: world, child: tof1, translation: [0, 0, 3], rpy_deg: [180, 0, 90] }  # ... or
//     roll pitch yaw
//
// Every problem is an error with the calibration file's line and column.
#pragma once

#include <filesystem>
#include <vector>

#include "graph/model/diagnostics.hpp"
#include "graph/model/resolved_graph.hpp"

namespace ptg::graph {

// `referenced_at`: where the graph names the file, for a file that cannot be read.
std::vector<StaticTransform> load_calibration_file(const std::filesystem::path& file,
                                                   const SourceLocation& referenced_at,
                                                   Diagnostics& diagnostics);

}  // namespace ptg::graph
