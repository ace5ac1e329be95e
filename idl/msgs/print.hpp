// A readable, YAML-like dump of any catalog message, for logs and the spy:
//
//   ptg::msg::Detections:
//     header: {stamp_ns: 1700000000000000000, frame_id: world, seq: 3, source: detector1}
//     camera: kinect1
//     items:  # 2
//       - index: 0
//         centroid: {x: 1.2, y: 0.4, z: 0.9}
//
// Long sequences are cut after PrintOptions::max_elements with a count of the rest; octet
// buffers (images, masks) print as their size and first bytes.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>

#include "idl/msgs/traits.hpp"

namespace ptg::msgs {

struct PrintOptions {
  std::size_t max_elements = 8;  // per sequence or array; 0 prints all
  bool type_line = true;         // start with "ptg::msg::Type:"
};

namespace detail {

// Scalar formatting, out of line: shortest round-trip form for floats, names for enums.
void append_scalar(std::string& out, double v);
void append_scalar(std::string& out, float v);
void append_scalar(std::string& out, bool v);
void append_scalar(std::string& out, std::int64_t v);
void append_scalar(std::string& out, std::uint64_t v);
void append_char(std::string& out, char v);
void append_string(std::string& out, std::string_view v);  // quoted when YAML needs it
void append_bytes(std::string& out, const std::uint8_t* data, std::size_t size, std::size_t shown);

class Printer {
 public:
  explicit Printer(const PrintOptions& options) : options_(options) {}
  std::string& out() { return out_; }

  // Is this value printed on one line ("{x: 1, y: 2}", "[1, 2]", "3")?
  template <class T>
  static constexpr bool inline_value() {
    if constexpr (Scalar<T> || StringLike<T> || std::is_same_v<T, char>) {
      return true;
    } else if constexpr (IsVector<T>::value || IsArray<T>::value) {
      using E = typename T::value_type;
      return Scalar<E> || std::is_same_v<E, char> || std::is_same_v<E, std::uint8_t>;
    } else if constexpr (Reflected<T>) {
      return []<class... F>(std::tuple<F...>*) {
        return ((Scalar<F> || TextLike<F>)&&...);
      }(static_cast<typename reflect::StructInfo<T>::FieldTypes*>(nullptr));
    } else {
      return false;
    }
  }

  template <class T>
  void value_inline(const T& v) {
    if constexpr (ReflectedEnum<T>) {
      const auto& names = reflect::EnumInfo<T>::kNames;
      const auto index = static_cast<std::size_t>(v);
      if (index < names.size()) {
        out_ += names[index];
      } else {
        out_ += "<invalid " + std::to_string(index) + ">";
      }
    } else if constexpr (std::is_same_v<T, bool>) {
      append_scalar(out_, v);
    } else if constexpr (std::is_same_v<T, char>) {
      append_char(out_, v);
    } else if constexpr (std::is_floating_point_v<T>) {
      append_scalar(out_, v);
    } else if constexpr (std::is_signed_v<T> && std::is_integral_v<T>) {
      append_scalar(out_, static_cast<std::int64_t>(v));
    } else if constexpr (std::is_integral_v<T>) {
      append_scalar(out_, static_cast<std::uint64_t>(v));
    } else if constexpr (std::is_same_v<T, std::string>) {
      append_string(out_, v);
    } else if constexpr (IsFixedString<T>::value) {
      append_string(out_, std::string_view(v.c_str()));
    } else if constexpr (IsArray<T>::value && std::is_same_v<ElementType<T>, char>) {
      // Fixed char arrays of plain types hold NUL-terminated text.
      std::size_t n = 0;
      while (n < v.size() && v[n] != '\0') ++n;
      append_string(out_, std::string_view(v.data(), n));
    } else if constexpr (std::is_same_v<ElementType<T>, std::uint8_t>) {
      append_bytes(out_, v.data(), v.size(), std::min<std::size_t>(shown(v.size()), 16));
    } else if constexpr (IsVector<T>::value || IsArray<T>::value) {
      out_ += '[';
      const auto n = shown(v.size());
      for (std::size_t i = 0; i < n; ++i) {
        if (i != 0) out_ += ", ";
        value_inline(v[i]);
      }
      if (n < v.size())
        out_ += (n != 0 ? ", ... (" : "... (") + std::to_string(v.size() - n) + " more)";
      out_ += ']';
    } else if constexpr (Reflected<T>) {
      out_ += '{';
      bool first = true;
      reflect::for_each_field(v, [&](const reflect::Field& f, const auto& field) {
        if (!first) out_ += ", ";
        first = false;
        out_ += f.name;
        out_ += ": ";
        value_inline(field);
      });
      out_ += '}';
    }
  }

  // A mapping's fields, one per line at `indent` spaces.
  template <Reflected T>
  void fields(const T& v, std::size_t indent) {
    reflect::for_each_field(v, [&](const reflect::Field& f, const auto& field) {
      out_.append(indent, ' ');
      out_ += f.name;
      member(field, indent);
    });
  }

 private:
  std::size_t shown(std::size_t size) const {
    return options_.max_elements == 0 ? size : std::min(size, options_.max_elements);
  }

  // After "name": the rest of the line and any nested lines.
  template <class T>
  void member(const T& v, std::size_t indent) {
    if constexpr (inline_value<T>()) {
      out_ += ": ";
      value_inline(v);
      out_ += '\n';
    } else if constexpr (Reflected<T>) {
      out_ += ":\n";
      fields(v, indent + 2);
    } else {  // a sequence or array of structs
      out_ += ":";
      if (v.empty()) {
        out_ += " []\n";
        return;
      }
      out_ += "  # " + std::to_string(v.size()) + "\n";
      const auto n = shown(v.size());
      for (std::size_t i = 0; i < n; ++i) item(v[i], indent + 2);
      if (n < v.size()) {
        out_.append(indent + 2, ' ');
        out_ += "# ... " + std::to_string(v.size() - n) + " more\n";
      }
    }
  }

  template <class T>
  void item(const T& v, std::size_t indent) {
    out_.append(indent, ' ');
    out_ += "- ";
    if constexpr (inline_value<T>()) {
      value_inline(v);
      out_ += '\n';
    } else {
      // The first field goes on the dash's line, the others align under it.
      std::string nested;
      Printer sub(options_);
      sub.fields(v, indent + 2);
      nested = std::move(sub.out());
      out_ += nested.substr(indent + 2);
    }
  }

  PrintOptions options_;
  std::string out_;
};

}  // namespace detail

template <Reflected T>
std::string to_yaml(const T& m, const PrintOptions& options = {}) {
  detail::Printer printer(options);
  std::size_t indent = 0;
  if (options.type_line) {
    printer.out() += type_name<T>();
    printer.out() += ":\n";
    indent = 2;
  }
  printer.fields(m, indent);
  return std::move(printer.out());
}

}  // namespace ptg::msgs
