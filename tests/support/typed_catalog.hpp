// GoogleTest type lists over the catalog, named by their IDL type.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "idl/msgs/traits.hpp"

namespace ptg::testing {

template <class Tuple>
struct ToTestingTypes;
template <class... T>
struct ToTestingTypes<std::tuple<T...>> {
  using type = ::testing::Types<T...>;
};

using AllStructTypes = ToTestingTypes<msgs::reflect::AllStructs>::type;
using TopicMessageTypes = ToTestingTypes<msgs::reflect::TopicTypes>::type;

struct CatalogTypeName {
  template <class T>
  static std::string GetName(int /*index*/) {
    return std::string(msgs::short_type_name(msgs::type_name<T>()));
  }
};

// The plain FullHD/depth types hold megabytes: fewer random trials for them.
template <class T>
constexpr int trials_for(int normal) {
  return sizeof(T) > (std::size_t{1} << 20U) ? 2 : normal;
}

}  // namespace ptg::testing
