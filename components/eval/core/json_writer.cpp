#include "components/eval/core/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace ptg::eval {
namespace {

template <typename T>
std::string chars_of(T value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (error != std::errc()) throw std::logic_error("pteval: JSON number formatting failed");
  return std::string(buffer, end);
}

void append_escaped(std::string& out, char c) {
  static constexpr char kHex[] = "0123456789abcdef";
  switch (c) {
    case '"':
      out += "\\\"";
      return;
    case '\\':
      out += "\\\\";
      return;
    case '\b':
      out += "\\b";
      return;
    case '\f':
      out += "\\f";
      return;
    case '\n':
      out += "\\n";
      return;
    case '\r':
      out += "\\r";
      return;
    case '\t':
      out += "\\t";
      return;
    default:
      break;
  }
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x20) {
    out += c;  // UTF-8 passes through unchanged
    return;
  }
  out += "\\u00";
  out += kHex[byte >> 4];
  out += kHex[byte & 0x0f];
}

}  // namespace

std::string json_quote(std::string_view value) {
  std::string out = "\"";
  for (const char c : value) append_escaped(out, c);
  out += '"';
  return out;
}

void JsonWriter::before_value() {
  if (scopes_.empty()) {
    if (!out_.empty()) throw std::logic_error("pteval: a JSON document holds one value");
    return;
  }
  if (scopes_.back() == Scope::kObject) {
    if (!key_pending_) throw std::logic_error("pteval: a JSON object member needs a key");
    key_pending_ = false;
    return;
  }
  if (!first_in_scope_) out_ += ',';
  first_in_scope_ = false;
}

void JsonWriter::open(Scope scope, char bracket) {
  before_value();
  out_ += bracket;
  scopes_.push_back(scope);
  first_in_scope_ = true;
}

void JsonWriter::close(Scope scope, char bracket) {
  if (scopes_.empty() || scopes_.back() != scope || key_pending_) {
    throw std::logic_error("pteval: unbalanced JSON object or array");
  }
  out_ += bracket;
  scopes_.pop_back();
  first_in_scope_ = false;  // the closed container was a value of its parent
}

JsonWriter& JsonWriter::begin_object() {
  open(Scope::kObject, '{');
  return *this;
}
JsonWriter& JsonWriter::end_object() {
  close(Scope::kObject, '}');
  return *this;
}
JsonWriter& JsonWriter::begin_array() {
  open(Scope::kArray, '[');
  return *this;
}
JsonWriter& JsonWriter::end_array() {
  close(Scope::kArray, ']');
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (scopes_.empty() || scopes_.back() != Scope::kObject || key_pending_) {
    throw std::logic_error("pteval: a JSON key outside an object or twice in a row");
  }
  if (!first_in_scope_) out_ += ',';
  first_in_scope_ = false;
  out_ += json_quote(name);
  out_ += ':';
  key_pending_ = true;
  return *this;
}

JsonWriter& JsonWriter::number(double value) {
  if (!std::isfinite(value)) return null();
  before_value();
  out_ += chars_of(value);  // the shortest text that parses back to the same double
  return *this;
}

JsonWriter& JsonWriter::integer(std::int64_t value) {
  before_value();
  out_ += chars_of(value);
  return *this;
}

JsonWriter& JsonWriter::count(std::uint64_t value) {
  before_value();
  out_ += chars_of(value);
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view value) {
  before_value();
  out_ += json_quote(value);
  return *this;
}

JsonWriter& JsonWriter::boolean(bool value) {
  before_value();
  out_ += value ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::numbers(std::span<const double> values) {
  begin_array();
  for (const double v : values) number(v);
  return end_array();
}

JsonWriter& JsonWriter::raw(std::string_view json) {
  before_value();
  out_ += json;
  return *this;
}

const std::string& JsonWriter::str() const {
  if (!scopes_.empty()) throw std::logic_error("pteval: JSON document still has open scopes");
  return out_;
}

}  // namespace ptg::eval
