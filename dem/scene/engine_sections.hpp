#pragma once
// The engine's two scene sections, as the aggregate and flyby stages both carry them
// (docs/scene_dem.md): `material` (the contact law) and `integration` (the step and the
// solvers). The engine itself (dem/engine/) takes the parsed structs and reads no scene.
#include <string>
#include <vector>

#include "core/config.hpp"
#include "dem/engine/material.hpp"
#include "dem/engine/simulation.hpp"

namespace tidalfrag::dem {

// Reads a scene's material section:
//   preset (phi27|phi32|phi35|phi38, default phi35), cohesion_preset (none|C0.8|C2.1|C5.2),
//   mu_S, beta, cohesion (Pa; override the presets), mu_R, mu_T, eps_N, eps_S,
//   k_N, k_S (N/m, 0 = derived), max_overlap_fraction, expected_max_speed (m/s, or
//   `escape`, the default), normal_law (linear|hertz, default linear), effective_modulus
//   (Pa, the Hertz law's E*; derived when absent).
// An undefined node gives the defaults (phi35, no cohesion).
MaterialParameters read_material(ConfigNode node);

// Reads a scene's integration section: time_step, steps_per_contact, gravity_interval,
// gravity_solver (tree|direct), opening_angle, tree_leaf_size, quadrupole, skin_fraction,
// overlap_warning, overlap_abort. `effects` are the stage's effects; the engine's are
// taken from them (others, such as stellar_tide or sintering, are left to the caller).
// gravity = "none" unless self_gravity is among them.
SimulationOptions read_integration(ConfigNode node, const DemEffects& effects);

}  // namespace tidalfrag::dem
