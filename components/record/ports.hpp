// Port names of the recorder and the player: one per catalog topic type, in snake case
// ("DepthImage" -> depth_image, "ToFFrame" -> tof_frame), so a graph names what it records:
//   inputs: { depth_image: kinect1/depth, ground_truth: truth }
#pragma once

#include <cctype>
#include <string>
#include <string_view>

namespace ptg::record {

inline std::string port_name(std::string_view type) {
  std::string t(type);
  if (const auto at = t.find("ToF"); at != std::string::npos) t.replace(at, 3, "Tof");
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (std::isupper(c) != 0) {
      const bool after_word = i > 0 && (std::islower(static_cast<unsigned char>(t[i - 1])) != 0 ||
                                        std::isdigit(static_cast<unsigned char>(t[i - 1])) != 0);
      if (after_word) out += '_';
      out += static_cast<char>(std::tolower(c));
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace ptg::record
