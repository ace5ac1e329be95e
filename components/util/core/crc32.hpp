// CRC-32 as MCAP uses it for chunk, data section and summary checksums: the zlib/IEEE 802.3
// polynomial (reflected 0xEDB88320), initial value 0xFFFFFFFF, final complement. The check value
// of "123456789" is 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace ptg::util {

// Incremental CRC-32: feed the bytes in any number of pieces, read value() at any point.
class Crc32 {
 public:
  void update(std::span<const std::byte> bytes);
  // The CRC of everything fed so far (does not change the state).
  [[nodiscard]] std::uint32_t value() const { return ~state_; }
  void reset() { state_ = kInitialState; }

 private:
  static constexpr std::uint32_t kInitialState = 0xFFFFFFFFU;
  std::uint32_t state_ = kInitialState;
};

// The CRC-32 of one buffer.
[[nodiscard]] std::uint32_t crc32(std::span<const std::byte> bytes);

}  // namespace ptg::util
