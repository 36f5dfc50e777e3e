#include "dem/scene/engine_sections.hpp"

#include <algorithm>

#include "core/number_format.hpp"
#include "dem/engine/gravity/gravity.hpp"

namespace tidalfrag::dem {
MaterialParameters read_material(ConfigNode node) {
  MaterialParameters m;
  apply_friction_preset(m, node.choice<FrictionPreset>("preset", FrictionPreset::phi35));
  m.cohesion = cohesion_preset(node.choice<CohesionPreset>("cohesion_preset", CohesionPreset::none));
  const Dimension none = dim::dimensionless;
  m.mu_S = node.quantity("mu_S", none, m.mu_S, Range::nonnegative());
  m.beta = node.quantity("beta", none, m.beta, Range::closed(0.0, 1.0));
  m.cohesion = node.quantity("cohesion", dim::pressure, m.cohesion, Range::nonnegative());
  m.mu_R = node.quantity("mu_R", none, m.mu_R, Range::nonnegative());
  m.mu_T = node.quantity("mu_T", none, m.mu_T, Range::nonnegative());
  m.eps_N = node.quantity("eps_N", none, m.eps_N, Range{0.0, 1.0, false, true});
  m.eps_S = node.quantity("eps_S", none, m.eps_S, Range{0.0, 1.0, false, true});
  m.k_N = node.quantity("k_N", dim::stiffness, m.k_N, Range::nonnegative());
  m.k_S = node.quantity("k_S", dim::stiffness, m.k_S, Range::nonnegative());
  m.max_overlap_fraction =
      node.quantity("max_overlap_fraction", none, m.max_overlap_fraction, Range{0.0, 0.5, false, true});
  // Read only when given, so that a scene without them resolves as before.
  if (node.has("normal_law")) m.normal_law = node.string("normal_law", std::nullopt, normal_law_names());
  if (node.has("effective_modulus"))
    m.effective_modulus = node.quantity("effective_modulus", dim::pressure, std::nullopt, Range::positive());
  // `escape` (default) or a speed.
  if (node.has("expected_max_speed") && node.string("expected_max_speed") != "escape")
    m.expected_max_speed = node.quantity("expected_max_speed", dim::velocity, std::nullopt, Range::positive());
  else {
    node.string("expected_max_speed", std::string("escape"));  // recorded in the resolved scene
    m.expected_max_speed = 0.0;
  }
  return m;
}

SimulationOptions read_integration(ConfigNode node, const DemEffects& effects) {
  SimulationOptions o;
  const Dimension none = dim::dimensionless;
  o.time_step = node.quantity("time_step", dim::time, 0.0, Range::nonnegative());
  o.steps_per_contact = node.quantity("steps_per_contact", none, 30.0, Range::at_least(5.0));
  o.gravity_interval = static_cast<int>(node.integer("gravity_interval", 1, 1, 100000));
  const GravityMethod solver = node.choice<GravityMethod>("gravity_solver", GravityMethod::tree);
  o.opening_angle = node.quantity("opening_angle", none, 0.5, Range{0.0, 1.5, false, true});
  o.tree_leaf_size = static_cast<int>(node.integer("tree_leaf_size", 8, 1, 256));
  o.quadrupole = node.boolean("quadrupole", true);
  o.skin_fraction = node.quantity("skin_fraction", none, 0.5, Range{0.0, 10.0, false, true});
  o.overlap_warning = node.quantity("overlap_warning", none, 0.03, Range::positive());
  o.overlap_abort = node.quantity("overlap_abort", none, 0.25, Range{0.0, 1.0, false, true});
  if (o.overlap_abort <= o.overlap_warning)
    node.fail("overlap_abort", "must exceed overlap_warning (" +
                                   readable_number(o.overlap_warning) + ")");
  o.effects = effects & engine_effects();
  o.gravity = o.effects.has(DemEffect::self_gravity) ? choice_name(solver) : "none";
  return o;
}

}  // namespace tidalfrag::dem
