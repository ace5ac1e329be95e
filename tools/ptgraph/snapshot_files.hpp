// The files `ptgraph spy snapshot` writes of one heavy sample: PNG for images, depth and ToF
// frames (a colour-mapped picture at FILE and the raw 16-bit values beside it), PCD for clouds.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graph/spy/snapshot.hpp"

namespace ptg::tools {

// Writes `sample` to `file` (and its companions); the paths written, or empty with `error`.
std::vector<std::filesystem::path> write_snapshot(const spy::HeavySample& sample,
                                                  const std::filesystem::path& file,
                                                  std::string& error);

}  // namespace ptg::tools
