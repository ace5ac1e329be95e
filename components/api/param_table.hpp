// Params bound to the fields of a config struct, each declared once: name, unit, range or
// choices, and doc beside the field it fills. A param's default is that field's value in a
// default-constructed Config, so the default is written in one place (the struct), and from()
// fills a Config from a component's validated params: no hand-written reading by name.
//
//   struct CounterParams { double absent_s = 0.5; double rate_hz = 1.0; std::string zones; };
//   const ParamTable<CounterParams>& counter_params() {
//     static const auto table = ParamTable<CounterParams>()
//         .required("zones", &CounterParams::zones, "", "zones file")
//         .param("absent_s", &CounterParams::absent_s, "s", {0.01, 60}, "unseen this long: done")
//         .param("rate_hz", &CounterParams::rate_hz, "Hz", {0.1, 100}, "rate of FlowCount");
//     return table;
//   }
//   Contract("counter.flow", "...").params(counter_params()) ...
//   const CounterParams p = counter_params().from(setup.params());
//
// A field is a member pointer (&Config::gate_m) or an accessor returning a reference to it
// ([](Config& c) -> double& { return c.noise.accel_density; }). Plain C++.
#pragma once

#include <concepts>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "components/api/contract.hpp"

namespace ptg::component {

namespace detail {

template <class Config, class Field>
decltype(auto) field_of(Config& config, const Field& field) {
  if constexpr (std::is_member_object_pointer_v<Field>) {
    return (config.*field);
  } else {
    return field(config);
  }
}

template <class Config, class Field>
using FieldType =
    std::remove_cvref_t<decltype(field_of(std::declval<Config&>(), std::declval<const Field&>()))>;

}  // namespace detail

template <class Config>
class ParamTable {
 public:
  // A number: int fields become int params, floating-point fields double params.
  template <class Field>
  ParamTable param(std::string name, Field field, std::string unit, Range range,
                   std::string doc) const& {
    using T = detail::FieldType<Config, Field>;
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                  "a number param binds a number field");
    ParamSpec spec;
    spec.name = std::move(name);
    spec.kind = std::is_integral_v<T> ? ParamKind::kInt : ParamKind::kDouble;
    Config defaults{};
    const T value = detail::field_of(defaults, field);
    if constexpr (std::is_integral_v<T>) {
      spec.default_value = static_cast<std::int64_t>(value);
    } else {
      spec.default_value = static_cast<double>(value);
    }
    spec.unit = std::move(unit);
    spec.min = range.min;
    spec.max = range.max;
    spec.doc = std::move(doc);
    std::string key = spec.name;
    return with(std::move(spec), [field, key = std::move(key)](Config& c, const Params& p) {
      if constexpr (std::is_integral_v<T>) {
        detail::field_of(c, field) = static_cast<T>(p.integer(key));
      } else {
        detail::field_of(c, field) = static_cast<T>(p.number(key));
      }
    });
  }

  template <class Field>
  ParamTable flag(std::string name, Field field, std::string doc) const& {
    static_assert(std::is_same_v<detail::FieldType<Config, Field>, bool>,
                  "a flag binds a bool field");
    ParamSpec spec;
    spec.name = std::move(name);
    spec.kind = ParamKind::kBool;
    Config defaults{};
    spec.default_value = static_cast<bool>(detail::field_of(defaults, field));
    spec.doc = std::move(doc);
    std::string key = spec.name;
    return with(std::move(spec), [field, key = std::move(key)](Config& c, const Params& p) {
      detail::field_of(c, field) = p.flag(key);
    });
  }

  // A text field; `choices` empty: any text.
  template <class Field>
  ParamTable text(std::string name, Field field, std::vector<std::string> choices,
                  std::string doc) const& {
    static_assert(std::is_same_v<detail::FieldType<Config, Field>, std::string>,
                  "a text param binds a std::string field");
    ParamSpec spec;
    spec.name = std::move(name);
    spec.kind = ParamKind::kString;
    Config defaults{};
    spec.default_value = detail::field_of(defaults, field);
    spec.choices = std::move(choices);
    spec.doc = std::move(doc);
    std::string key = spec.name;
    return with(std::move(spec), [field, key = std::move(key)](Config& c, const Params& p) {
      detail::field_of(c, field) = p.text(key);
    });
  }

  // An enum field, written as one of the named choices; the default is the field's value's name.
  template <class Field, class E = detail::FieldType<Config, Field>>
  ParamTable choice(std::string name, Field field, std::vector<std::pair<std::string, E>> names,
                    std::string doc) const& {
    static_assert(std::is_enum_v<E>, "a choice binds an enum field");
    ParamSpec spec;
    spec.name = std::move(name);
    spec.kind = ParamKind::kString;
    Config defaults{};
    const E value = detail::field_of(defaults, field);
    for (const auto& [text, e] : names) {
      spec.choices.push_back(text);
      if (e == value) spec.default_value = text;
    }
    if (!spec.default_value) {
      throw std::invalid_argument("param '" + spec.name + "': the field's default has no name");
    }
    spec.doc = std::move(doc);
    std::string key = spec.name;
    return with(std::move(spec), [field, names, key = std::move(key)](Config& c, const Params& p) {
      const auto& given = p.text(key);
      for (const auto& [text, e] : names) {
        if (text == given) {
          detail::field_of(c, field) = e;
          return;
        }
      }
      throw std::out_of_range("param '" + key + "': '" + given + "' is not one of its choices");
    });
  }

  // A number or text the graph must give (no default).
  template <class Field>
  ParamTable required(std::string name, Field field, std::string unit, std::string doc) const& {
    using T = detail::FieldType<Config, Field>;
    ParamSpec spec;
    spec.name = std::move(name);
    spec.unit = std::move(unit);
    spec.doc = std::move(doc);
    if constexpr (std::is_same_v<T, std::string>) {
      spec.kind = ParamKind::kString;
    } else {
      static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                    "a required param binds a text or number field");
      spec.kind = std::is_integral_v<T> ? ParamKind::kInt : ParamKind::kDouble;
    }
    std::string key = spec.name;
    return with(std::move(spec), [field, key = std::move(key)](Config& c, const Params& p) {
      if constexpr (std::is_same_v<T, std::string>) {
        detail::field_of(c, field) = p.text(key);
      } else if constexpr (std::is_integral_v<T>) {
        detail::field_of(c, field) = static_cast<T>(p.integer(key));
      } else {
        detail::field_of(c, field) = static_cast<T>(p.number(key));
      }
    });
  }

  // The string param declared last names a file (or folder) the component reads, or writes.
  ParamTable reads_file() const& { return marked(FileRole::kReads); }
  ParamTable writes_file() const& { return marked(FileRole::kWrites); }

  // Runs after every param is filled: fields derived from others (a symmetric matrix's mirror).
  ParamTable then(std::function<void(Config&)> derive) const& {
    ParamTable next = *this;
    next.derive_.push_back(std::move(derive));
    return next;
  }

  // Every bound field from `params` (validated: each declared param present, of its kind),
  // the rest as in Config{}.
  Config from(const Params& params) const {
    Config c{};
    for (const auto& fill : fills_) fill(c, params);
    for (const auto& d : derive_) d(c);
    return c;
  }

  const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  ParamTable marked(FileRole role) const {
    if (specs_.empty() || specs_.back().kind != ParamKind::kString) {
      throw std::invalid_argument("only a string param names a file");
    }
    ParamTable next = *this;
    next.specs_.back().file = role;
    return next;
  }

  ParamTable with(ParamSpec spec, std::function<void(Config&, const Params&)> fill) const {
    for (const auto& s : specs_) {
      if (s.name == spec.name) throw std::invalid_argument("param '" + s.name + "' bound twice");
    }
    ParamTable next = *this;
    next.specs_.push_back(std::move(spec));
    next.fills_.push_back(std::move(fill));
    return next;
  }

  std::vector<ParamSpec> specs_;
  std::vector<std::function<void(Config&, const Params&)>> fills_;
  std::vector<std::function<void(Config&)>> derive_;
};

}  // namespace ptg::component
