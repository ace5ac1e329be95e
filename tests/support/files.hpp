// Reading a whole file in tests.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ptg::testing {

// The bytes of `path`, or "" when it cannot be read.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

#ifdef PTG_SOURCE_DIR
// ../shared/data beside the checkout (or $PTG_SHARED_DATA): real recordings, which tests skip
// with a message when absent.
inline std::filesystem::path shared_data() {
  const char* env = std::getenv("PTG_SHARED_DATA");
  return env != nullptr ? std::filesystem::path(env)
                        : std::filesystem::path(PTG_SOURCE_DIR) / "../shared/data";
}
#endif

}  // namespace ptg::testing
