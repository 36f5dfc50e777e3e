// Solver choice by name, as a scene spells it (integration.gravity_solver: tree|direct).
#include <stdexcept>

#include "dem/engine/gravity/gravity.hpp"

namespace tidalfrag::dem {

std::unique_ptr<GravitySolver> make_gravity(GravityMethod method, const GravityOptions& options) {
  switch (method) {
    case GravityMethod::tree:
      return make_tree_gravity(options);
    case GravityMethod::direct:
      return make_direct_gravity(options);
  }
  throw std::invalid_argument("gravity solver " + std::to_string(static_cast<int>(method)) + " is unknown");
}

std::unique_ptr<GravitySolver> make_gravity(const std::string& name, const GravityOptions& options) {
  for (const auto& [method, method_name] : ChoiceTable<GravityMethod>::entries)
    if (name == method_name) return make_gravity(method, options);
  std::string allowed;
  for (const auto& n : choice_names<GravityMethod>()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw std::invalid_argument("gravity solver '" + name + "' is unknown; allowed: " + allowed);
}

}  // namespace tidalfrag::dem
