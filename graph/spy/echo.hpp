// `spy echo`'s decoding and filtering: CDR bytes of any catalog type as a value tree, and
// filter expressions over its fields.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "idl/msgs/value.hpp"

namespace ptg::spy {

// Decodes `cdr` (with its encapsulation header) as the catalog type `type_name`
// ("ptg::msg::Detections"). nullopt for a type that is not in the catalog; throws
// msgs::MalformedMessage for bytes that do not decode as the type.
std::optional<msgs::Value> decode_catalog(std::string_view type_name,
                                          std::span<const std::byte> cdr);
bool in_catalog(std::string_view type_name);

// "items[*].confidence > 0.5 && camera == kinect1": conditions joined by &&, each a field path
// (msgs::select), an operator (== != < <= > >=) and a literal (a number, true, false, or text,
// quoted or not). A path with [*] holds when any element does.
class SampleFilter {
 public:
  // nullopt with `error` naming what is wrong.
  static std::optional<SampleFilter> parse(std::string_view expression, std::string& error);
  // False when a path does not exist in the sample (with `error` naming it).
  bool matches(const msgs::Value& sample, std::string& error) const;

 private:
  enum class Op { kEq, kNe, kLt, kLe, kGt, kGe };
  struct Condition {
    std::string path;
    Op op = Op::kEq;
    std::string literal;
  };
  std::vector<Condition> conditions_;
};

}  // namespace ptg::spy
