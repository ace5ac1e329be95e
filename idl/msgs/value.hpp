// A catalog message as a tree of plain values, so that a tool shows every type the same way:
// the spy's echo (YAML, JSON lines, one field, filters over fields). Octet sequences (image and
// cloud buffers) become their size and first bytes, never their content.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "idl/msgs/traits.hpp"

namespace ptg::msgs {

struct Value {
  enum class Kind { kBool, kInt, kUint, kFloat, kText, kBytes, kList, kMap };
  Kind kind = Kind::kMap;
  bool flag = false;
  std::int64_t int_value = 0;
  std::uint64_t uint_value = 0;
  double float_value = 0;
  std::string text;               // kText; kBytes: the first bytes (at most kBytesShown)
  std::size_t byte_count = 0;     // kBytes
  std::vector<std::string> keys;  // kMap: field names, parallel to items
  std::vector<Value> items;       // kList elements, kMap field values

  static constexpr std::size_t kBytesShown = 16;

  // kMap: the field of that name, nullptr when there is none.
  const Value* field(std::string_view name) const;
  // kBool, kInt, kUint, kFloat as a double (for comparisons); false for other kinds.
  bool as_number(double& out) const;
};

// One line of JSON: maps as objects, lists as arrays, bytes as {"bytes": N, "first": "hex"},
// NaN and infinities as null (JSON has no such numbers).
std::string to_json(const Value& value);
// Block YAML at `indent` spaces: a map's fields one per line, short lists and maps of scalars
// inline ("{x: 1, y: 2}").
std::string to_yaml(const Value& value, std::size_t indent = 0);

// The values at a path: "header.stamp_ns", "items[0].centroid", "items[*].confidence" (every
// element). Empty with `error` set when the path names a field the type does not have or an
// index past the end; `error` names the first step that failed.
std::vector<const Value*> select(const Value& root, std::string_view path, std::string& error);

namespace detail {

template <class T>
Value to_value(const T& v);

inline Value scalar_value(bool v) {
  Value out;
  out.kind = Value::Kind::kBool;
  out.flag = v;
  return out;
}
inline Value signed_value(std::int64_t v) {
  Value out;
  out.kind = Value::Kind::kInt;
  out.int_value = v;
  return out;
}
inline Value unsigned_value(std::uint64_t v) {
  Value out;
  out.kind = Value::Kind::kUint;
  out.uint_value = v;
  return out;
}
inline Value float_value(double v) {
  Value out;
  out.kind = Value::Kind::kFloat;
  out.float_value = v;
  return out;
}
inline Value text_value(std::string_view v) {
  Value out;
  out.kind = Value::Kind::kText;
  out.text = v;
  return out;
}
inline Value bytes_value(const std::uint8_t* data, std::size_t size) {
  Value out;
  out.kind = Value::Kind::kBytes;
  out.byte_count = size;
  const std::size_t shown = size < Value::kBytesShown ? size : Value::kBytesShown;
  out.text.assign(reinterpret_cast<const char*>(data), shown);
  return out;
}

template <class T>
Value to_value(const T& v) {
  if constexpr (ReflectedEnum<T>) {
    const auto& names = reflect::EnumInfo<T>::kNames;
    const auto index = static_cast<std::size_t>(v);
    return text_value(index < names.size() ? std::string(names[index])
                                           : "<invalid " + std::to_string(index) + ">");
  } else if constexpr (std::is_same_v<T, bool>) {
    return scalar_value(v);
  } else if constexpr (std::is_same_v<T, char>) {
    return text_value(std::string_view(&v, v == '\0' ? 0 : 1));
  } else if constexpr (std::is_floating_point_v<T>) {
    return float_value(static_cast<double>(v));
  } else if constexpr (std::is_signed_v<T> && std::is_integral_v<T>) {
    return signed_value(static_cast<std::int64_t>(v));
  } else if constexpr (std::is_integral_v<T>) {
    return unsigned_value(static_cast<std::uint64_t>(v));
  } else if constexpr (std::is_same_v<T, std::string>) {
    return text_value(v);
  } else if constexpr (IsFixedString<T>::value) {
    return text_value(std::string_view(v.c_str()));
  } else if constexpr (IsArray<T>::value && std::is_same_v<ElementType<T>, char>) {
    std::size_t n = 0;
    while (n < v.size() && v[n] != '\0') ++n;
    return text_value(std::string_view(v.data(), n));
  } else if constexpr (std::is_same_v<ElementType<T>, std::uint8_t>) {
    return bytes_value(v.data(), v.size());
  } else if constexpr (IsVector<T>::value || IsArray<T>::value) {
    Value out;
    out.kind = Value::Kind::kList;
    out.items.reserve(v.size());
    for (const auto& e : v) out.items.push_back(to_value(e));
    return out;
  } else {
    static_assert(Reflected<T>, "not a catalog type");
    Value out;
    out.kind = Value::Kind::kMap;
    reflect::for_each_field(v, [&](const reflect::Field& f, const auto& field) {
      out.keys.emplace_back(f.name);
      out.items.push_back(to_value(field));
    });
    return out;
  }
}

}  // namespace detail

template <Reflected T>
Value to_value(const T& message) {
  return detail::to_value(message);
}

}  // namespace ptg::msgs
