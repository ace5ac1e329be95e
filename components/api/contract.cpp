#include "components/api/contract.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace ptg::component {

const char* kind_name(ParamKind kind) {
  switch (kind) {
    case ParamKind::kBool:
      return "bool";
    case ParamKind::kInt:
      return "int";
    case ParamKind::kDouble:
      return "double";
    case ParamKind::kString:
      return "string";
  }
  return "?";
}

std::string to_string(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const {
      std::array<char, 32> buf{};
      const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
      return {buf.data(), ec == std::errc{} ? end : buf.data()};
    }
    std::string operator()(const std::string& v) const { return v; }
  };
  return std::visit(Visitor{}, value);
}

std::string range_text(const ParamSpec& spec) {
  if (!spec.min || !spec.max) return "";
  const auto bound = [&](double v) {
    return spec.kind == ParamKind::kInt ? to_string(static_cast<std::int64_t>(v)) : to_string(v);
  };
  return bound(*spec.min) + ".." + bound(*spec.max);
}

const ParamValue& Params::at(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("no param '" + name + "'");
  return it->second;
}

double Params::number(const std::string& name) const {
  const auto& v = at(name);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw std::out_of_range("param '" + name + "' is not a number");
}

std::int64_t Params::integer(const std::string& name) const {
  const auto& v = at(name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  throw std::out_of_range("param '" + name + "' is not an int");
}

bool Params::flag(const std::string& name) const {
  const auto& v = at(name);
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  throw std::out_of_range("param '" + name + "' is not a bool");
}

const std::string& Params::text(const std::string& name) const {
  const auto& v = at(name);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw std::out_of_range("param '" + name + "' is not a string");
}

Contract::Contract(std::string type, std::string doc)
    : type_(std::move(type)), doc_(std::move(doc)) {}

void Contract::check_new_name(const std::string& name, const char* what) const {
  const bool taken =
      std::any_of(inputs_.begin(), inputs_.end(), [&](const auto& p) { return p.name == name; }) ||
      std::any_of(outputs_.begin(), outputs_.end(),
                  [&](const auto& p) { return p.name == name; }) ||
      std::any_of(params_.begin(), params_.end(), [&](const auto& p) { return p.name == name; });
  if (name.empty() || taken) {
    throw std::invalid_argument("contract " + type_ + ": " + what + " '" + name +
                                "' is empty or declared twice");
  }
}

Contract& Contract::input(std::string name, std::string message_type, std::string doc) {
  check_new_name(name, "input");
  inputs_.push_back({std::move(name), std::move(message_type), true, std::move(doc), {}});
  return *this;
}

Contract& Contract::optional_input(std::string name, std::string message_type, std::string doc) {
  check_new_name(name, "input");
  inputs_.push_back({std::move(name), std::move(message_type), false, std::move(doc), {}});
  return *this;
}

Contract& Contract::output(std::string name, std::string message_type, TrafficModel traffic,
                           std::string doc) {
  check_new_name(name, "output");
  outputs_.push_back(
      {std::move(name), std::move(message_type), false, std::move(doc), std::move(traffic)});
  return *this;
}

Contract& Contract::params(const std::vector<ParamSpec>& specs) {
  for (const auto& spec : specs) {
    check_new_name(spec.name, "param");
    params_.push_back(spec);
  }
  return *this;
}

Contract& Contract::number_param(std::string name, ParamKind kind, ParamValue default_value,
                                 std::string unit, Range range, std::string doc) {
  check_new_name(name, "param");
  params_.push_back({std::move(name),
                     kind,
                     std::move(default_value),
                     std::move(unit),
                     range.min,
                     range.max,
                     {},
                     std::move(doc)});
  return *this;
}

Contract& Contract::param(std::string name, double default_value, std::string unit, Range range,
                          std::string doc) {
  return number_param(std::move(name), ParamKind::kDouble, ParamValue(default_value),
                      std::move(unit), range, std::move(doc));
}

Contract& Contract::param(std::string name, std::int64_t default_value, std::string unit,
                          Range range, std::string doc) {
  return number_param(std::move(name), ParamKind::kInt, ParamValue(default_value), std::move(unit),
                      range, std::move(doc));
}

Contract& Contract::param(std::string name, bool default_value, std::string doc) {
  check_new_name(name, "param");
  params_.push_back({std::move(name),
                     ParamKind::kBool,
                     ParamValue(default_value),
                     "",
                     std::nullopt,
                     std::nullopt,
                     {},
                     std::move(doc)});
  return *this;
}

Contract& Contract::param(std::string name, std::string default_value,
                          std::vector<std::string> choices, std::string doc) {
  check_new_name(name, "param");
  if (!choices.empty() &&
      std::find(choices.begin(), choices.end(), default_value) == choices.end()) {
    throw std::invalid_argument("contract " + type_ + ": default '" + default_value +
                                "' of param '" + name + "' is not among its choices");
  }
  params_.push_back({std::move(name), ParamKind::kString, ParamValue(std::move(default_value)), "",
                     std::nullopt, std::nullopt, std::move(choices), std::move(doc)});
  return *this;
}

Contract& Contract::required_param(std::string name, ParamKind kind, std::string unit,
                                   std::string doc) {
  check_new_name(name, "param");
  params_.push_back({std::move(name),
                     kind,
                     std::nullopt,
                     std::move(unit),
                     std::nullopt,
                     std::nullopt,
                     {},
                     std::move(doc)});
  return *this;
}

Contract& Contract::not_runnable(std::string reason) {
  not_runnable_reason_ = std::move(reason);
  return *this;
}

const std::string& Contract::not_runnable_reason() const {
  static const std::string kNone;
  static const std::string kNoImplementation = "no implementation is registered for this type";
  if (not_runnable_reason_) return *not_runnable_reason_;
  return factory_ ? kNone : kNoImplementation;
}

Contract& Contract::implementation(Factory factory) {
  if (!factory) throw std::invalid_argument("component " + type_ + ": empty factory");
  factory_ = std::move(factory);
  return *this;
}

template <class Specs>
const PortSpec* find_in(const Specs& specs, const std::string& name) {
  const auto it =
      std::find_if(specs.begin(), specs.end(), [&](const auto& p) { return p.name == name; });
  return it == specs.end() ? nullptr : &*it;
}

const PortSpec* Contract::find_input(const std::string& name) const {
  return find_in(inputs_, name);
}
const PortSpec* Contract::find_output(const std::string& name) const {
  return find_in(outputs_, name);
}
const ParamSpec* Contract::find_param(const std::string& name) const {
  const auto it =
      std::find_if(params_.begin(), params_.end(), [&](const auto& p) { return p.name == name; });
  return it == params_.end() ? nullptr : &*it;
}

namespace traffic {

double input_rate(const InputTraffic& inputs, const std::string& input) {
  const auto it = inputs.find(input);
  return it == inputs.end() ? 0.0 : it->second.messages_per_second;
}

TrafficModel at_param_rate(double bytes_per_message, std::string rate_param) {
  return [bytes_per_message, rate_param](const Params& p, const InputTraffic&) {
    return Traffic{bytes_per_message, p.number(rate_param)};
  };
}

TrafficModel image(std::string width_param, std::string height_param, double bytes_per_pixel,
                   std::string rate_param) {
  return [=](const Params& p, const InputTraffic&) {
    return Traffic{kHeaderBytes + p.number(width_param) * p.number(height_param) * bytes_per_pixel,
                   p.number(rate_param)};
  };
}

TrafficModel per_input_message(double bytes_per_message, std::string input) {
  return [bytes_per_message, input](const Params&, const InputTraffic& inputs) {
    return Traffic{bytes_per_message, input_rate(inputs, input)};
  };
}

TrafficModel forwarded(std::string input) {
  return [input](const Params&, const InputTraffic& inputs) {
    const auto it = inputs.find(input);
    return it == inputs.end() ? Traffic{} : it->second;
  };
}

TrafficModel fixed(double bytes_per_message, double messages_per_second) {
  return [=](const Params&, const InputTraffic&) {
    return Traffic{bytes_per_message, messages_per_second};
  };
}

}  // namespace traffic

}  // namespace ptg::component
