// A small streaming JSON writer for pteval's reports: compact output, escaped strings, numbers
// that read back to the same double, NaN and infinities as null. Misuse (a value where a key is
// due, an unbalanced end) throws std::logic_error rather than writing broken JSON.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ptg::eval {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);  // inside an object, before each value
  JsonWriter& number(double value);        // non-finite -> null
  JsonWriter& integer(std::int64_t value);
  JsonWriter& count(std::uint64_t value);
  JsonWriter& string(std::string_view value);
  JsonWriter& boolean(bool value);
  JsonWriter& null();
  JsonWriter& numbers(std::span<const double> values);  // an array of number()
  JsonWriter& raw(std::string_view json);  // an already-written JSON value, e.g. from to_json

  // The document; throws std::logic_error while an object or array is still open.
  const std::string& str() const;

 private:
  enum class Scope { kObject, kArray };
  void before_value();
  void open(Scope scope, char bracket);
  void close(Scope scope, char bracket);

  std::string out_;
  std::vector<Scope> scopes_;
  bool first_in_scope_ = true;
  bool key_pending_ = false;  // inside an object, a key was written and awaits its value
};

// value as a JSON string literal, quotes included.
std::string json_quote(std::string_view value);

}  // namespace ptg::eval
