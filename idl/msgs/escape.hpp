// Double-quoted text with its quotes, backslashes and control characters escaped, for the JSON
// (`\u00XX`) and YAML (`\xXX`) the message printers write. Internal to idl/msgs.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <string_view>

namespace ptg::msgs::detail {

enum class Escapes { kJson, kYaml };

inline void append_quoted(std::string& out, std::string_view s, Escapes escapes) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          std::array<char, 8> hex{};
          std::snprintf(hex.data(), hex.size(), escapes == Escapes::kJson ? "\\u%04x" : "\\x%02x",
                        static_cast<unsigned char>(c));
          out += hex.data();
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

}  // namespace ptg::msgs::detail
