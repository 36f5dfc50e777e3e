#pragma once
// The pile's rotation state at the start of the flyby (the paper's supplementary runs
// vary it): scene key flyby.initial_spin, applied to the settled pile before the run
// as a rigid rotation about its centre of mass (docs/scene_flyby.md).
#include <array>
#include <optional>

#include "core/config.hpp"
#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

// Angular velocity (rad/s) in the flyby frame: orbit in the x-y plane, periastron along
// +x, orbital angular momentum along +z (prograde spin has omega_z > 0).
using SpinVector = std::array<double, 3>;

// flyby.initial_spin: either {period, axis} (axis: three numbers, normalised; the sign
// gives the sense of rotation) or {vector: [wx, wy, wz] rad/s}. Absent: std::nullopt.
// Bad input is a ConfigError naming the key.
std::optional<SpinVector> read_initial_spin(ConfigNode node);

// Sets every particle into rigid rotation with angular velocity omega about the pile's
// centre of mass, keeping the centre-of-mass velocity: v_i = v_cm + omega x (r_i - r_cm),
// and each sphere's own spin w_i = omega.
void set_rigid_rotation(ParticleArrays& p, const SpinVector& omega);

}  // namespace tidalfrag::dem
