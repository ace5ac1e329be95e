#include "components/util/core/crc32.hpp"

#include <array>

namespace ptg::util {
namespace {

constexpr std::uint32_t kReflectedPolynomial = 0xEDB88320U;

// Four tables for slicing-by-4: a recording is checksummed twice on read (chunk CRC and data
// section CRC), so the byte-at-a-time loop would dominate replay start-up for large files.
using CrcTables = std::array<std::array<std::uint32_t, 256>, 4>;

constexpr CrcTables make_tables() {
  CrcTables tables{};
  for (std::uint32_t byte = 0; byte < 256; ++byte) {
    std::uint32_t crc = byte;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1U) != 0 ? (crc >> 1U) ^ kReflectedPolynomial : crc >> 1U;
    }
    tables[0][byte] = crc;
  }
  for (std::size_t byte = 0; byte < 256; ++byte) {
    for (std::size_t slice = 1; slice < tables.size(); ++slice) {
      const std::uint32_t previous = tables[slice - 1][byte];
      tables[slice][byte] = (previous >> 8U) ^ tables[0][previous & 0xFFU];
    }
  }
  return tables;
}

constexpr CrcTables kTables = make_tables();

static_assert(kTables[0][1] == 0x77073096U, "CRC-32 table does not match the zlib polynomial");

}  // namespace

void Crc32::update(std::span<const std::byte> bytes) {
  std::uint32_t crc = state_;
  std::size_t i = 0;
  for (; i + 4 <= bytes.size(); i += 4) {
    crc ^= static_cast<std::uint32_t>(bytes[i]) | (static_cast<std::uint32_t>(bytes[i + 1]) << 8U) |
           (static_cast<std::uint32_t>(bytes[i + 2]) << 16U) |
           (static_cast<std::uint32_t>(bytes[i + 3]) << 24U);
    crc = kTables[3][crc & 0xFFU] ^ kTables[2][(crc >> 8U) & 0xFFU] ^
          kTables[1][(crc >> 16U) & 0xFFU] ^ kTables[0][crc >> 24U];
  }
  for (; i < bytes.size(); ++i) {
    crc = (crc >> 8U) ^ kTables[0][(crc ^ static_cast<std::uint32_t>(bytes[i])) & 0xFFU];
  }
  state_ = crc;
}

std::uint32_t crc32(std::span<const std::byte> bytes) {
  Crc32 crc;
  crc.update(bytes);
  return crc.value();
}

}  // namespace ptg::util
