// Random contents for any catalog message, driven by the generated field lists, for
// property-style tests: every field of every type gets a value, so a field the CDR code forgot
// would show up as a difference.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "idl/msgs/traits.hpp"

namespace ptg::testing {

enum class Sizes {
  kSmall,     // sequences of 0..6 elements, strings of 0..12 characters
  kEmpty,     // every sequence and string empty
  kAtBounds,  // bounded sequences and strings exactly at their bound, unbounded ones small
  kHuge,      // sequences of scalars with 2^20 elements (or their bound), of structs 64
};

struct RandomOptions {
  Sizes sizes = Sizes::kSmall;
  bool special_floats = false;  // NaN, infinities, -0, denormals among the values
};

class MessageRandomizer {
 public:
  MessageRandomizer(std::uint64_t seed, RandomOptions options) : rng_(seed), options_(options) {}

  template <class T>
  void fill(T& value, std::size_t max_size = 0) {
    if constexpr (msgs::ReflectedEnum<T>) {
      const auto n = msgs::reflect::EnumInfo<T>::kNames.size();
      value = static_cast<T>(uniform(0, n - 1));
    } else if constexpr (std::is_same_v<T, bool>) {
      value = (rng_() & 1U) != 0;
    } else if constexpr (std::is_same_v<T, char>) {
      value = static_cast<char>(uniform(32, 126));
    } else if constexpr (std::is_floating_point_v<T>) {
      value = random_float<T>();
    } else if constexpr (std::is_integral_v<T>) {
      value = static_cast<T>(rng_());
    } else if constexpr (std::is_same_v<T, std::string>) {
      value = random_text(string_length(0));
    } else if constexpr (msgs::IsFixedString<T>::value) {
      value = random_text(string_length(msgs::IsFixedString<T>::kCapacity));
    } else if constexpr (msgs::IsArray<T>::value) {
      for (auto& e : value) fill(e);
    } else if constexpr (msgs::IsVector<T>::value) {
      using E = typename T::value_type;
      value.resize(sequence_length<E>(max_size));
      if constexpr (msgs::Reflected<E>) {
        // Only the outer level is huge: a huge sequence of huge structs would not fit in memory.
        const auto saved = options_.sizes;
        if (saved == Sizes::kHuge) options_.sizes = Sizes::kSmall;
        for (auto& e : value) fill(e);
        options_.sizes = saved;
      } else {
        for (auto& e : value) fill(e);
      }
    } else if constexpr (msgs::Reflected<T>) {
      msgs::reflect::for_each_field(
          value, [&](const msgs::reflect::Field& f, auto& field) { fill(field, f.max_size); });
    } else {
      static_assert(sizeof(T) == 0, "no random generator for this field type");
    }
  }

 private:
  std::size_t uniform(std::size_t lo, std::size_t hi) {
    return std::uniform_int_distribution<std::size_t>(lo, hi)(rng_);
  }

  template <class F>
  F random_float() {
    if (options_.special_floats && uniform(0, 3) == 0) {
      constexpr F kSpecial[] = {
          std::numeric_limits<F>::quiet_NaN(),  std::numeric_limits<F>::infinity(),
          -std::numeric_limits<F>::infinity(),  -F(0),
          std::numeric_limits<F>::denorm_min(), std::numeric_limits<F>::max(),
          std::numeric_limits<F>::lowest()};
      return kSpecial[uniform(0, std::size(kSpecial) - 1)];
    }
    return std::uniform_real_distribution<F>(F(-1e4), F(1e4))(rng_);
  }

  std::string random_text(std::size_t n) {
    std::string s(n, ' ');
    for (auto& c : s) c = static_cast<char>(uniform(32, 126));
    return s;
  }

  std::size_t string_length(std::size_t capacity) {
    switch (options_.sizes) {
      case Sizes::kEmpty:
        return 0;
      case Sizes::kAtBounds:
        return capacity != 0 ? capacity : uniform(0, 12);
      case Sizes::kHuge:
        return capacity != 0 ? capacity : 4096;
      case Sizes::kSmall:
        break;
    }
    return uniform(0, capacity != 0 ? std::min<std::size_t>(capacity, 12) : 12);
  }

  template <class E>
  std::size_t sequence_length(std::size_t bound) {
    switch (options_.sizes) {
      case Sizes::kEmpty:
        return 0;
      case Sizes::kAtBounds:
        return bound != 0 ? bound : uniform(0, 6);
      case Sizes::kHuge:
        if constexpr (msgs::Reflected<E>) return bound != 0 ? bound : 64;
        return bound != 0 ? bound : std::size_t{1} << 20U;
      case Sizes::kSmall:
        break;
    }
    return uniform(0, bound != 0 ? std::min<std::size_t>(bound, 6) : 6);
  }

  std::mt19937_64 rng_;
  RandomOptions options_;
};

// On the heap: the plain image types are several megabytes.
template <class T>
std::unique_ptr<T> random_message(std::uint64_t seed, RandomOptions options = {}) {
  auto m = std::make_unique<T>();
  MessageRandomizer(seed, options).fill(*m);
  return m;
}

}  // namespace ptg::testing
