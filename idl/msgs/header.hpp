// Reading and stamping the common header of any topic message, MessageHeader or PlainHeader.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "idl/msgs/traits.hpp"

namespace ptg::msgs {

// Longest frame id or source name the headers hold (fixed_string<64>, char[64] with its NUL).
inline constexpr std::size_t kMaxNameLength = 63;

namespace detail {
inline std::string_view text_of(const eprosima::fastrtps::fixed_string<64>& s) {
  return s.c_str();
}
inline std::string_view text_of(const std::array<char, 64>& s) {
  return {s.data(), strnlen(s.data(), s.size())};
}
inline void set_text(eprosima::fastrtps::fixed_string<64>& s, std::string_view v) {
  s = std::string(v);
}
inline void set_text(std::array<char, 64>& s, std::string_view v) {
  s.fill('\0');
  std::memcpy(s.data(), v.data(), std::min(v.size(), kMaxNameLength));
}
}  // namespace detail

template <TopicMessage T>
std::int64_t stamp_ns(const T& m) {
  return m.header().stamp_ns();
}
template <TopicMessage T>
std::uint64_t sequence_number(const T& m) {
  return m.header().seq();
}
template <TopicMessage T>
std::string_view frame_id(const T& m) {
  return detail::text_of(m.header().frame_id());
}
template <TopicMessage T>
std::string_view source(const T& m) {
  return detail::text_of(m.header().source());
}

// Names longer than kMaxNameLength are cut.
template <TopicMessage T>
void set_source(T& m, std::string_view name) {
  detail::set_text(m.header().source(), name.substr(0, kMaxNameLength));
}
template <TopicMessage T>
void set_frame_id(T& m, std::string_view frame) {
  detail::set_text(m.header().frame_id(), frame.substr(0, kMaxNameLength));
}

// Stamps the messages of one writer: its source name, a frame, and a sequence number that grows
// by one per message. Names longer than the header holds are refused here, once, rather than
// silently cut on every message.
class Stamper {
 public:
  Stamper(std::string source, std::string frame_id)
      : source_(checked(std::move(source), "source")),
        frame_id_(checked(std::move(frame_id), "frame_id")) {}

  template <TopicMessage T>
  void stamp(T& m, std::int64_t acquisition_stamp_ns) {
    auto& h = m.header();
    h.stamp_ns(acquisition_stamp_ns);
    h.seq(next_seq_++);
    detail::set_text(h.frame_id(), frame_id_);
    detail::set_text(h.source(), source_);
  }

  std::uint64_t next_sequence() const { return next_seq_; }
  const std::string& source() const { return source_; }
  const std::string& frame_id() const { return frame_id_; }

 private:
  static std::string checked(std::string value, const char* field) {
    if (value.size() > kMaxNameLength) {
      throw std::invalid_argument(std::string("header ") + field + " '" + value + "' has " +
                                  std::to_string(value.size()) + " characters, at most " +
                                  std::to_string(kMaxNameLength) + " fit");
    }
    return value;
  }

  std::string source_;
  std::string frame_id_;
  std::uint64_t next_seq_ = 0;
};

}  // namespace ptg::msgs
