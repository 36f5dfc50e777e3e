#pragma once
// Re-equilibrating a settled pile under another contact law. The aggregate is settled
// with a soft spring (fast settling); the flyby's k_N (1% overlap at the escape speed)
// is ~10^2 times stiffer, so the settled overlaps would store ~10^2 times their static
// energy, comparable to the binding energy, and the pile would pop. A short damped run
// at the new k_N, with gravity and no tide, lets each contact relax to the overlap the
// new spring carries (an expansion of a few 1e-3 of the radius, on the sound-crossing
// time, a few contact times), then the pile is put back at rest.
#include "dem/material.hpp"
#include "dem/particles.hpp"
#include "dem/simulation.hpp"

namespace tidalfrag::dem {

struct RelaxReport {
  double duration = 0.0;             // s simulated
  std::uint64_t steps = 0;
  double max_overlap_before = 0.0;   // of the smaller radius, first step
  double max_overlap_after = 0.0;
  std::size_t contacts_after = 0;
  double kinetic_to_potential = 0.0;  // K / |U| before zeroing the velocities
  double radius_change = 0.0;        // relative change of the second-moment radius
};

// Runs `contact_times` contact times of the resolved material (velocity drag with an
// e-folding time of a tenth of that), zeroes velocities and spins, and returns the
// pile with its centre of mass where it was. `options` supplies gravity and effects;
// external fields are not attached.
ParticleArrays relax_under_contact_law(ParticleArrays pile, const MaterialParameters& material,
                                       SimulationOptions options, double contact_times,
                                       RelaxReport* report = nullptr);

}  // namespace tidalfrag::dem
