// Compile-time facts about catalog types, derived from the generated field lists.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "idl/reflect.hpp"

namespace ptg::msgs {

template <class T>
concept Reflected = reflect::StructInfo<std::remove_cvref_t<T>>::kReflected;

template <class T>
concept ReflectedEnum = reflect::EnumInfo<std::remove_cvref_t<T>>::kReflected;

// A message that travels on a topic: a catalog struct whose first field is the header.
template <class T>
concept TopicMessage = Reflected<T> && reflect::StructInfo<std::remove_cvref_t<T>>::kTopic;

// The DDS type name, "ptg::msg::Detections".
template <Reflected T>
constexpr std::string_view type_name() {
  return reflect::StructInfo<T>::kName;
}

// "Detections" from "ptg::msg::Detections": the name graph files use.
constexpr std::string_view short_type_name(std::string_view full) {
  const auto at = full.rfind(':');
  return at == std::string_view::npos ? full : full.substr(at + 1);
}

template <class T>
struct IsFixedString : std::false_type {};
template <std::size_t N>
struct IsFixedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {
  static constexpr std::size_t kCapacity = N;
};

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};

template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};

// Element type of a vector or array, void for anything else (usable in if constexpr conditions).
template <class T>
struct ElementOf {
  using type = void;
};
template <class T>
requires(IsVector<T>::value || IsArray<T>::value) struct ElementOf<T> {
  using type = typename T::value_type;
};
template <class T>
using ElementType = typename ElementOf<T>::type;

template <class T>
concept Scalar = std::is_arithmetic_v<T> || ReflectedEnum<T>;

template <class T>
concept StringLike = std::is_same_v<T, std::string> || IsFixedString<T>::value;

// Text of any kind, including the NUL-terminated char arrays of plain types.
template <class T>
concept TextLike = StringLike<T> ||(IsArray<T>::value&& std::is_same_v<ElementType<T>, char>);

}  // namespace ptg::msgs
