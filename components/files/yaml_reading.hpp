// What the YAML file readers share (graph files, calibration, the inventory, zones, cube models,
// scenarios). Included by their .cpp files only: yaml-cpp stays out of every other header.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "components/files/diagnostics.hpp"

namespace ptg::files {

// Where a YAML mark is, for a diagnostic: 1-based line and column; 0, 0 when yaml-cpp has no
// mark (a node that was made, not read).
SourceLocation location(const std::string& file, const YAML::Mark& mark);
inline SourceLocation location(const std::string& file, const YAML::Node& node) {
  return location(file, node.Mark());
}

}  // namespace ptg::files
