// Files read into messages. PCL and OpenCV stay inside readers.cpp.
#pragma once

#include <filesystem>

#include "idl/fastdds/sensors.h"

namespace ptg::source {

// A PCD file (ascii, binary or binary_compressed; with or without rgb) as an organized or
// unorganized cloud; NaN points kept. Throws std::runtime_error naming the file.
msg::PointCloud read_pcd(const std::filesystem::path& file);

// An image file (PNG, JPEG, PPM, BMP, TIFF) as rgb8 (colour), mono8 (grey) or mono16 (16-bit
// grey). Throws std::runtime_error naming the file.
msg::Image read_image(const std::filesystem::path& file);

}  // namespace ptg::source
