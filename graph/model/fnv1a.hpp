// FNV-1a, 64 bits: the content hashes graph tools compare across machines (a host's graph files,
// a deployment's release). Not cryptographic: it tells versions apart, it authenticates nothing.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ptg::graph {

class Fnv1a {
 public:
  void add(std::string_view bytes) {
    for (const char ch : bytes) {
      h_ ^= static_cast<unsigned char>(ch);
      h_ *= kPrime;
    }
  }
  // 16 lowercase hex digits.
  std::string hex() const {
    std::string out(16, '0');
    constexpr const char* kDigits = "0123456789abcdef";
    std::uint64_t h = h_;
    for (int i = 15; i >= 0; --i) {
      out[static_cast<std::size_t>(i)] = kDigits[h & 0xFU];
      h >>= 4U;
    }
    return out;
  }

 private:
  static constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t h_ = 14695981039346656037ULL;
};

}  // namespace ptg::graph
