// CDR (XCDR1, little endian, with the 4-byte encapsulation header): exactly the bytes a DDS
// writer puts in a sample's payload, so recordings, the spy and traffic accounting agree with
// the wire.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "idl/msgs/bounds.hpp"
#include "idl/msgs/traits.hpp"

namespace ptg::msgs {

// A payload that does not decode as the expected type: truncated, or not CDR at all.
class MalformedMessage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kEncapsulationBytes = 4;

// Bytes of m on the wire (payload, encapsulation included, without RTPS overhead).
template <Reflected T>
std::size_t serialized_size(const T& m) {
  return kEncapsulationBytes + T::getCdrSerializedSize(m);
}

// Upper bound for any value of T; huge for types with unbounded sequences.
template <Reflected T>
std::size_t max_serialized_size() {
  return kEncapsulationBytes + T::getMaxCdrSerializedSize();
}

namespace detail {
using SerializeFn = void (*)(const void* message, char* out, std::size_t capacity,
                             std::size_t* written);
using DeserializeFn = void (*)(void* message, const char* in, std::size_t size);
void serialize_with(SerializeFn fn, const void* message, std::vector<std::byte>& out,
                    std::size_t size);
void deserialize_with(DeserializeFn fn, void* message, std::span<const std::byte> in,
                      std::string_view type);

template <class T>
void serialize_into(const void* message, char* out, std::size_t capacity, std::size_t* written) {
  eprosima::fastcdr::FastBuffer buffer(out, capacity);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  static_cast<const T*>(message)->serialize(cdr);
  *written = cdr.getSerializedDataLength();
}

template <class T>
void deserialize_from(void* message, const char* in, std::size_t size) {
  // Fast CDR reads through a non-const buffer but does not write to it.
  eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(in), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.read_encapsulation();
  static_cast<T*>(message)->deserialize(cdr);
}
}  // namespace detail

// Throws std::invalid_argument when a bounded sequence holds more than its bound.
template <Reflected T>
std::vector<std::byte> serialize(const T& m) {
  if (auto error = bound_violation(m)) {
    throw std::invalid_argument(std::string(type_name<T>()) + "." + *error);
  }
  std::vector<std::byte> out;
  detail::serialize_with(&detail::serialize_into<T>, &m, out, serialized_size(m));
  return out;
}

// Throws MalformedMessage naming the type (and the field, for a broken bound) when the bytes do
// not decode as T.
template <Reflected T>
void deserialize(std::span<const std::byte> in, T& m) {
  detail::deserialize_with(&detail::deserialize_from<T>, &m, in, type_name<T>());
  if (auto error = bound_violation(m)) {
    throw MalformedMessage(std::string(type_name<T>()) + "." + *error);
  }
}

}  // namespace ptg::msgs
