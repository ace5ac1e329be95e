#include "idl/msgs/value.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "idl/msgs/escape.hpp"
#include "idl/msgs/print.hpp"

namespace ptg::msgs {

namespace {

void json_string(std::string& out, std::string_view s) {
  detail::append_quoted(out, s, detail::Escapes::kJson);
}

std::string hex_of(std::string_view bytes) {
  std::string hex;
  constexpr const char* kDigits = "0123456789abcdef";
  for (const char ch : bytes) {
    const auto b = static_cast<unsigned char>(ch);
    hex += kDigits[b >> 4U];
    hex += kDigits[b & 0xFU];
  }
  return hex;
}

// A list as [a, b], a map as {k: a, l: b}: JSON's and YAML's flow style, which differ only in
// how they write keys and items.
template <class Key, class Item>
void append_flow(std::string& out, const Value& v, Key key, Item item) {
  const bool map = v.kind == Value::Kind::kMap;
  out += map ? '{' : '[';
  for (std::size_t i = 0; i < v.items.size(); ++i) {
    if (i != 0) out += ", ";
    if (map) {
      key(out, v.keys[i]);
      out += ": ";
    }
    item(out, v.items[i]);
  }
  out += map ? '}' : ']';
}

void append_json(std::string& out, const Value& v) {
  switch (v.kind) {
    case Value::Kind::kBool:
      out += v.flag ? "true" : "false";
      break;
    case Value::Kind::kInt:
      out += std::to_string(v.int_value);
      break;
    case Value::Kind::kUint:
      out += std::to_string(v.uint_value);
      break;
    case Value::Kind::kFloat:
      if (std::isfinite(v.float_value)) {
        detail::append_scalar(out, v.float_value);
      } else {
        out += "null";
      }
      break;
    case Value::Kind::kText:
      json_string(out, v.text);
      break;
    case Value::Kind::kBytes:
      out += "{\"bytes\": " + std::to_string(v.byte_count) + ", \"first\": \"" + hex_of(v.text) +
             "\"}";
      break;
    case Value::Kind::kList:
    case Value::Kind::kMap:
      append_flow(out, v, json_string, append_json);
      break;
  }
}

bool is_scalar(const Value& v) {
  return v.kind != Value::Kind::kList && v.kind != Value::Kind::kMap;
}

// Printed on one line: scalars, and lists or maps of scalars.
bool is_inline(const Value& v) {
  if (is_scalar(v)) return true;
  for (const auto& item : v.items) {
    if (!is_scalar(item)) return false;
  }
  return true;
}

void append_yaml_inline(std::string& out, const Value& v) {
  switch (v.kind) {
    case Value::Kind::kBool:
      detail::append_scalar(out, v.flag);
      break;
    case Value::Kind::kInt:
      detail::append_scalar(out, v.int_value);
      break;
    case Value::Kind::kUint:
      detail::append_scalar(out, v.uint_value);
      break;
    case Value::Kind::kFloat:
      detail::append_scalar(out, v.float_value);
      break;
    case Value::Kind::kText:
      detail::append_string(out, v.text);
      break;
    case Value::Kind::kBytes:
      detail::append_bytes(out, reinterpret_cast<const std::uint8_t*>(v.text.data()), v.byte_count,
                           v.text.size());
      break;
    case Value::Kind::kList:
    case Value::Kind::kMap:
      append_flow(
          out, v, [](std::string& o, std::string_view key) { o += key; }, append_yaml_inline);
      break;
  }
}

void append_yaml_block(std::string& out, const Value& v, std::size_t indent);

// After "key": the rest of the line and any nested lines.
void append_yaml_member(std::string& out, const Value& v, std::size_t indent) {
  if (is_inline(v)) {
    out += ": ";
    append_yaml_inline(out, v);
    out += '\n';
  } else if (v.kind == Value::Kind::kMap) {
    out += ":\n";
    append_yaml_block(out, v, indent + 2);
  } else {
    out += ":  # " + std::to_string(v.items.size()) + "\n";
    append_yaml_block(out, v, indent + 2);
  }
}

void append_yaml_block(std::string& out, const Value& v, std::size_t indent) {
  if (v.kind == Value::Kind::kMap) {
    for (std::size_t i = 0; i < v.items.size(); ++i) {
      out.append(indent, ' ');
      out += v.keys[i];
      append_yaml_member(out, v.items[i], indent);
    }
  } else if (v.kind == Value::Kind::kList) {
    for (const auto& item : v.items) {
      out.append(indent, ' ');
      out += "- ";
      if (is_inline(item)) {
        append_yaml_inline(out, item);
        out += '\n';
      } else {
        // The first field goes on the dash's line, the others align under it.
        std::string nested;
        append_yaml_block(nested, item, indent + 2);
        out += nested.substr(std::min(nested.size(), indent + 2));
      }
    }
  } else {
    out.append(indent, ' ');
    append_yaml_inline(out, v);
    out += '\n';
  }
}

}  // namespace

const Value* Value::field(std::string_view name) const {
  if (kind != Kind::kMap) return nullptr;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == name) return &items[i];
  }
  return nullptr;
}

bool Value::as_number(double& out) const {
  switch (kind) {
    case Kind::kBool:
      out = flag ? 1 : 0;
      return true;
    case Kind::kInt:
      out = static_cast<double>(int_value);
      return true;
    case Kind::kUint:
      out = static_cast<double>(uint_value);
      return true;
    case Kind::kFloat:
      out = float_value;
      return true;
    default:
      return false;
  }
}

std::string to_json(const Value& value) {
  std::string out;
  append_json(out, value);
  return out;
}

std::string to_yaml(const Value& value, std::size_t indent) {
  std::string out;
  append_yaml_block(out, value, indent);
  return out;
}

std::vector<const Value*> select(const Value& root, std::string_view path, std::string& error) {
  std::vector<const Value*> at{&root};
  std::string walked;
  std::size_t i = 0;
  while (i < path.size()) {
    std::vector<const Value*> next;
    if (path[i] == '[') {
      const auto close = path.find(']', i);
      if (close == std::string_view::npos) {
        error = "'[' without ']' after '" + walked + "'";
        return {};
      }
      const std::string_view index = path.substr(i + 1, close - i - 1);
      const std::string step = walked + "[" + std::string(index) + "]";
      std::size_t n = 0;
      const bool every = index == "*";
      if (!every) {
        const auto [p, ec] = std::from_chars(index.data(), index.data() + index.size(), n);
        if (ec != std::errc() || p != index.data() + index.size() || index.empty()) {
          error = "'" + step + "': an index is a number or *";
          return {};
        }
      }
      for (const auto* v : at) {
        if (v->kind != Value::Kind::kList) {
          error = "'" + walked + "' is not a sequence";
          return {};
        }
        if (every) {
          for (const auto& item : v->items) next.push_back(&item);
        } else if (n < v->items.size()) {
          next.push_back(&v->items[n]);
        } else if (at.size() == 1) {
          error =
              "'" + step + "': the sequence has " + std::to_string(v->items.size()) + " element(s)";
          return {};
        }
      }
      walked = step;
      i = close + 1;
    } else {
      if (path[i] == '.') {
        if (walked.empty() || i + 1 >= path.size()) {
          error = "a path is field names joined by '.', like header.stamp_ns";
          return {};
        }
        ++i;
      }
      const auto end = path.find_first_of(".[", i);
      const std::string_view name = path.substr(i, end == std::string_view::npos ? end : end - i);
      if (name.empty()) {
        error = "empty field name after '" + walked + "'";
        return {};
      }
      for (const auto* v : at) {
        const Value* f = v->field(name);
        if (f == nullptr) {
          std::string fields;
          for (const auto& k : v->keys) fields += (fields.empty() ? "" : ", ") + k;
          error = "'" + (walked.empty() ? "" : walked + ".") + std::string(name) +
                  "': no such field" +
                  (v->kind == Value::Kind::kMap ? " (fields: " + fields + ")"
                                                : ", '" + walked + "' has no fields");
          return {};
        }
        next.push_back(f);
      }
      walked += (walked.empty() ? "" : ".") + std::string(name);
      i = end == std::string_view::npos ? path.size() : end;
    }
    at = std::move(next);
  }
  return at;
}

}  // namespace ptg::msgs
