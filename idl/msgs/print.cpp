#include "idl/msgs/print.hpp"

#include "idl/msgs/escape.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace ptg::msgs::detail {

namespace {

template <class F>
void append_float(std::string& out, F v) {
  if (std::isnan(v)) {
    out += ".nan";
    return;
  }
  if (std::isinf(v)) {
    out += v > 0 ? ".inf" : "-.inf";
    return;
  }
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), ec == std::errc{} ? end : buf.data());
}

bool needs_quotes(std::string_view v) {
  if (v.empty()) return true;
  if (v.front() == ' ' || v.back() == ' ') return true;
  static constexpr std::string_view kSpecial = ":#{}[],&*!|>'\"%@`\n\t\\";
  if (v.find_first_of(kSpecial) != std::string_view::npos) return true;
  static constexpr std::array<std::string_view, 8> kWords = {"true", "false", "null", "yes",
                                                             "no",   "on",    "off",  "~"};
  for (auto w : kWords) {
    if (v == w) return true;
  }
  // Something YAML would read as a number.
  double ignored = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), ignored);
  return ec == std::errc{} && ptr == v.data() + v.size();
}

}  // namespace

void append_scalar(std::string& out, double v) {
  append_float(out, v);
}
void append_scalar(std::string& out, float v) {
  append_float(out, v);
}
void append_scalar(std::string& out, bool v) {
  out += v ? "true" : "false";
}
void append_scalar(std::string& out, std::int64_t v) {
  out += std::to_string(v);
}
void append_scalar(std::string& out, std::uint64_t v) {
  out += std::to_string(v);
}

void append_char(std::string& out, char v) {
  append_string(out, std::string_view(&v, v == '\0' ? 0 : 1));
}

void append_string(std::string& out, std::string_view v) {
  if (!needs_quotes(v)) {
    out += v;
    return;
  }
  detail::append_quoted(out, v, detail::Escapes::kYaml);
}

void append_bytes(std::string& out, const std::uint8_t* data, std::size_t size, std::size_t shown) {
  out += "<" + std::to_string(size) + " bytes";
  if (shown != 0) out += ":";
  std::array<char, 4> hex{};
  for (std::size_t i = 0; i < shown; ++i) {
    std::snprintf(hex.data(), hex.size(), " %02x", data[i]);
    out += hex.data();
  }
  if (shown < size && shown != 0) out += " ...";
  out += ">";
}

}  // namespace ptg::msgs::detail
