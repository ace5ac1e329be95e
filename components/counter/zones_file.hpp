// Zones files (configs/zones/*.yaml): the floor polygons A (the exterior side of the door) and B
// (the interior) that counter.flow and `pteval flow` classify trajectories with. Every problem is
// reported as file:line:column; YAML stays here, outside the plain-C++ core.
//
//   a: [[1.5, 0.5], [4.5, 0.5], [4.5, 2.4], [1.5, 2.4]]   # metres, world frame, z up
//   b: [[1.5, 3.6], [4.5, 3.6], [4.5, 5.5], [1.5, 5.5]]
#pragma once

#include <filesystem>
#include <string>

#include "components/counter/core/zones.hpp"
#include "components/files/diagnostics.hpp"

namespace ptg::counting {

Zones load_zones(const std::filesystem::path& file, files::Diagnostics& diagnostics);
Zones parse_zones(const std::string& text, const std::string& file,
                  files::Diagnostics& diagnostics);
// Loads or throws std::runtime_error carrying every diagnostic.
Zones load_zones_or_throw(const std::filesystem::path& file);

}  // namespace ptg::counting
