// A moving test pattern for synthetic camera streams (util.image_source / util.image_check):
// the frame number is written into the first row as 64 black-or-white pixels, the rest is a
// diagonal gradient that shifts with the frame. The check decodes the number and verifies the
// gradient at sampled pixels, so a torn, stale or mixed-up frame is caught.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace ptg::util {

// rgb8, row-major, width*height*3 bytes; width at least 64.
void draw_test_pattern(std::span<std::uint8_t> rgb, std::size_t width, std::size_t height,
                       std::uint64_t frame);

// The frame number, or nullopt when the image is not an intact test pattern frame.
std::optional<std::uint64_t> read_test_pattern(std::span<const std::uint8_t> rgb, std::size_t width,
                                               std::size_t height);

}  // namespace ptg::util
