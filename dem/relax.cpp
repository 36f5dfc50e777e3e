#include "dem/relax.hpp"

#include <algorithm>
#include <cmath>

#include "dem/aggregate_builder.hpp"

namespace tidalfrag::dem {

ParticleArrays relax_under_contact_law(ParticleArrays pile, const MaterialParameters& material,
                                       SimulationOptions options, double contact_times, RelaxReport* report) {
  RelaxReport r;
  const double radius_before = second_moment_radius(pile);
  double c0[3];
  pile.centre_of_mass(c0);
  options.start_time = 0.0;
  Simulation sim(std::move(pile), material, options);
  const double duration = contact_times * sim.material().contact_time;
  const double factor = std::exp(-sim.time_step() / (0.1 * duration));
  sim.step();
  r.max_overlap_before = sim.quick_diagnostics().max_overlap_fraction;
  while (sim.time() < duration) {
    sim.step();
    sim.damp_velocities(factor);
  }
  const Diagnostics d = sim.diagnostics();
  r.duration = sim.time();
  r.steps = sim.step_count();
  r.max_overlap_after = d.max_overlap_fraction;
  r.contacts_after = d.contact_count;
  r.kinetic_to_potential = (d.kinetic_energy + d.rotational_energy) / std::max(std::fabs(d.gravitational_energy), 1e-300);
  ParticleArrays out = sim.particles();
  for (auto* v : {&out.vx, &out.vy, &out.vz, &out.wx, &out.wy, &out.wz}) std::fill(v->begin(), v->end(), 0.0);
  double c1[3], zero[3] = {0.0, 0.0, 0.0};
  out.centre_of_mass(c1);
  const double shift[3] = {c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]};
  out.shift(shift, zero);
  r.radius_change = second_moment_radius(out) / radius_before - 1.0;
  if (report) *report = r;
  return out;
}

}  // namespace tidalfrag::dem
