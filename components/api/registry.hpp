// The component registry: the only list of component types. Each adapter file registers its
// contract with PTG_REGISTER_COMPONENT; the registry is filled during static initialisation and
// read-only afterwards. Libraries holding adapters must be linked whole (CMake:
// $<LINK_LIBRARY:WHOLE_ARCHIVE,...>) so that no registration is dropped by the linker.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "components/api/contract.hpp"

namespace ptg::component {

class Registry {
 public:
  // Throws std::invalid_argument for a type registered twice.
  void add(Contract contract);
  const Contract* find(std::string_view type) const;
  std::vector<std::string> types() const;  // sorted
  const std::vector<Contract>& contracts() const { return contracts_; }

 private:
  std::vector<Contract> contracts_;
};

// Every component type linked into this program.
const Registry& builtin_registry();

namespace detail {
struct Registrar {
  explicit Registrar(Contract (*make)());
};
}  // namespace detail

}  // namespace ptg::component

#define PTG_REGISTER_COMPONENT_CAT2(a, b) a##b
#define PTG_REGISTER_COMPONENT_CAT(a, b) PTG_REGISTER_COMPONENT_CAT2(a, b)
// PTG_REGISTER_COMPONENT(function returning the Contract)
#define PTG_REGISTER_COMPONENT(make_contract)                                                    \
  namespace {                                                                                    \
  const ::ptg::component::detail::Registrar PTG_REGISTER_COMPONENT_CAT(ptg_registrar_,           \
                                                                       __LINE__)(make_contract); \
  }
