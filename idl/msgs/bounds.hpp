// Bounds of sequence<T, N> fields. Fast CDR neither enforces them on write nor on read, so a
// writer could overflow a bounded type's payload and a malformed sample could slip through.
#pragma once

#include <optional>
#include <string>

#include "idl/msgs/traits.hpp"

namespace ptg::msgs {

namespace detail {

template <class T>
void find_bound_violation(const T& value, std::size_t max_size, const std::string& path,
                          std::optional<std::string>& error) {
  if (error) return;
  if constexpr (IsVector<T>::value) {
    if (max_size != 0 && value.size() > max_size) {
      error = path + ": " + std::to_string(value.size()) + " elements, at most " +
              std::to_string(max_size) + " allowed";
      return;
    }
    if constexpr (Reflected<typename T::value_type> || IsVector<typename T::value_type>::value) {
      for (std::size_t i = 0; i < value.size() && !error; ++i) {
        find_bound_violation(value[i], 0, path + "[" + std::to_string(i) + "]", error);
      }
    }
  } else if constexpr (IsArray<T>::value) {
    if constexpr (Reflected<typename T::value_type>) {
      for (std::size_t i = 0; i < value.size() && !error; ++i) {
        find_bound_violation(value[i], 0, path + "[" + std::to_string(i) + "]", error);
      }
    }
  } else if constexpr (Reflected<T>) {
    reflect::for_each_field(value, [&](const reflect::Field& f, const auto& field) {
      find_bound_violation(field, f.max_size,
                           path.empty() ? std::string(f.name) : path + "." + std::string(f.name),
                           error);
    });
  }
}

}  // namespace detail

// The first field that holds more elements than its IDL bound, as "items[2].points.x: 9000
// elements, at most 8192 allowed"; nullopt when every bound holds.
template <Reflected T>
std::optional<std::string> bound_violation(const T& m) {
  std::optional<std::string> error;
  detail::find_bound_violation(m, 0, "", error);
  return error;
}

}  // namespace ptg::msgs
