// Solver choice by name, as a scene spells it (dem section: gravity: tree|direct).
#include <stdexcept>

#include "dem/engine/gravity/gravity.hpp"

namespace tidalfrag::dem {

std::unique_ptr<GravitySolver> make_gravity(const std::string& name, const GravityOptions& options) {
  if (name == "tree") return make_tree_gravity(options);
  if (name == "direct") return make_direct_gravity(options);
  throw std::invalid_argument("gravity solver '" + name + "' is unknown; allowed: tree, direct");
}

}  // namespace tidalfrag::dem
