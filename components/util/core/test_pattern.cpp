#include "components/util/core/test_pattern.hpp"

#include <algorithm>

namespace ptg::util {

namespace {
constexpr std::size_t kBits = 64;

std::uint8_t gradient(std::size_t x, std::size_t y, std::uint64_t frame) {
  return static_cast<std::uint8_t>((x + 2 * y + 4 * frame) & 0xFFU);
}
}  // namespace

void draw_test_pattern(std::span<std::uint8_t> rgb, std::size_t width, std::size_t height,
                       std::uint64_t frame) {
  if (width < kBits || rgb.size() < width * height * 3) return;
  for (std::size_t y = 0; y < height; ++y) {
    std::uint8_t* row = rgb.data() + y * width * 3;
    for (std::size_t x = 0; x < width; ++x) {
      const std::uint8_t g = gradient(x, y, frame);
      row[3 * x] = g;
      row[3 * x + 1] = static_cast<std::uint8_t>(255 - g);
      row[3 * x + 2] = static_cast<std::uint8_t>(g ^ 0x5AU);
    }
  }
  for (std::size_t bit = 0; bit < kBits && height > 0; ++bit) {
    const std::uint8_t v = ((frame >> bit) & 1U) != 0 ? 255 : 0;
    std::fill_n(rgb.data() + 3 * bit, 3, v);
  }
}

std::optional<std::uint64_t> read_test_pattern(std::span<const std::uint8_t> rgb, std::size_t width,
                                               std::size_t height) {
  if (width < kBits || height < 2 || rgb.size() < width * height * 3) return std::nullopt;
  std::uint64_t frame = 0;
  for (std::size_t bit = 0; bit < kBits; ++bit) {
    const std::uint8_t* p = rgb.data() + 3 * bit;
    if (p[0] != p[1] || p[1] != p[2] || (p[0] != 0 && p[0] != 255)) return std::nullopt;
    if (p[0] == 255) frame |= std::uint64_t{1} << bit;
  }
  // 64 samples spread over the image, the last row and column included.
  constexpr std::size_t kSamples = 64;
  for (std::size_t i = 0; i < kSamples; ++i) {
    const std::size_t y = 1 + (i * (height - 2)) / (kSamples - 1);
    const std::size_t x = (i * 7919) % width;
    const std::uint8_t* p = rgb.data() + (y * width + x) * 3;
    const std::uint8_t g = gradient(x, y, frame);
    if (p[0] != g || p[1] != 255 - g || p[2] != (g ^ 0x5AU)) return std::nullopt;
  }
  return frame;
}

}  // namespace ptg::util
