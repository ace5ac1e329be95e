#include "idl/msgs/serialize.hpp"

#include <fastcdr/exceptions/Exception.h>

namespace ptg::msgs::detail {

void serialize_with(SerializeFn fn, const void* message, std::vector<std::byte>& out,
                    std::size_t size) {
  out.resize(size);
  std::size_t written = 0;
  fn(message, reinterpret_cast<char*>(out.data()), out.size(), &written);
  out.resize(written);
}

void deserialize_with(DeserializeFn fn, void* message, std::span<const std::byte> in,
                      std::string_view type) {
  if (in.size() < kEncapsulationBytes) {
    throw MalformedMessage(std::string(type) + ": " + std::to_string(in.size()) +
                           " bytes, shorter than the 4-byte CDR encapsulation header");
  }
  try {
    fn(message, reinterpret_cast<const char*>(in.data()), in.size());
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw MalformedMessage(std::string(type) + ": payload of " + std::to_string(in.size()) +
                           " bytes does not decode: " + e.what());
  }
}

}  // namespace ptg::msgs::detail
