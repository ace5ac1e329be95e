#include "components/api/registry.hpp"

#include <algorithm>
#include <stdexcept>

namespace ptg::component {

void Registry::add(Contract contract) {
  if (find(contract.type()) != nullptr) {
    throw std::invalid_argument("component type '" + contract.type() + "' registered twice");
  }
  contracts_.push_back(std::move(contract));
}

const Contract* Registry::find(std::string_view type) const {
  const auto it = std::find_if(contracts_.begin(), contracts_.end(),
                               [&](const Contract& c) { return c.type() == type; });
  return it == contracts_.end() ? nullptr : &*it;
}

std::vector<std::string> Registry::types() const {
  std::vector<std::string> names;
  names.reserve(contracts_.size());
  for (const auto& c : contracts_) names.push_back(c.type());
  std::sort(names.begin(), names.end());
  return names;
}

namespace {
// Written only by Registrar constructors during static initialisation, before main().
Registry& mutable_builtin_registry() {
  static Registry registry;
  return registry;
}
}  // namespace

const Registry& builtin_registry() {
  return mutable_builtin_registry();
}

detail::Registrar::Registrar(Contract (*make)()) {
  mutable_builtin_registry().add(make());
}

}  // namespace ptg::component
