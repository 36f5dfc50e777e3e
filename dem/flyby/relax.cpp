#include "dem/flyby/relax.hpp"

#include <algorithm>
#include <cmath>

#include "dem/aggregate/aggregate_builder.hpp"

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
  sim.step();
  r.max_overlap_before = sim.quick_diagnostics().max_overlap_fraction;
  step_under_drag(sim, 0.1 * duration, [&](const Simulation& s) { return s.time() < duration; });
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

// --- the jammed start of a flyby ---------------------------------------------------------

namespace tidalfrag::dem {
namespace {

double coordination_of(std::size_t contacts, std::size_t n) {
  return n ? 2.0 * static_cast<double>(contacts) / static_cast<double>(n) : 0.0;
}

std::size_t touching_pairs_of(const ParticleArrays& pile, const MaterialParameters& material,
                              SimulationOptions options) {
  options.gravity = "none";
  options.effects.remove(DemEffect::self_gravity);
  return Simulation(pile, material, options).contacts().size();
}

}  // namespace

SettleCriterion read_settle_criterion(ConfigNode node, bool* enabled) {
  SettleCriterion c;
  if (enabled) *enabled = node.boolean("enabled", true);
  c.pop_contact_times =
      node.quantity("pop_contact_times", dim::dimensionless, c.pop_contact_times, Range::nonnegative());
  c.drag_contact_times =
      node.quantity("drag_contact_times", dim::dimensionless, c.drag_contact_times, Range::positive());
  c.window_contact_times =
      node.quantity("window_contact_times", dim::dimensionless, c.window_contact_times, Range::positive());
  c.max_contact_times =
      node.quantity("max_contact_times", dim::dimensionless, c.max_contact_times, Range::positive());
  if (c.max_contact_times < c.pop_contact_times + c.window_contact_times)
    node.fail("max_contact_times", "must be at least pop_contact_times + window_contact_times (" +
                                       std::to_string(c.pop_contact_times + c.window_contact_times) + ")");
  c.coordination_tolerance = node.quantity("coordination_tolerance", dim::dimensionless,
                                           c.coordination_tolerance, Range::closed(0.0, 1.0));
  c.kinetic_ratio = node.quantity("kinetic_ratio", dim::dimensionless, c.kinetic_ratio, Range::nonnegative());
  return c;
}

SettledStart settle_for_flyby(ParticleArrays pile, const MaterialParameters& material,
                              SimulationOptions options, const SettleCriterion& criterion) {
  SettledStart out;
  StartReport& r = out.report;
  const std::size_t n = pile.size();
  r.stored_coordination = coordination_of(touching_pairs_of(pile, material, options), n);
  const double radius_before = second_moment_radius(pile);
  double c0[3];
  pile.centre_of_mass(c0);
  options.start_time = 0.0;
  Simulation sim(std::move(pile), material, options);
  const double t_contact = sim.material().contact_time;
  const double window = criterion.window_contact_times * t_contact;
  const double cap = criterion.max_contact_times * t_contact;
  const double pop = criterion.pop_contact_times * t_contact;

  // The pop: a strong drag (as relax_under_contact_law).
  const auto before = [](double t) { return [t](const Simulation& s) { return s.time() + 0.5 * s.time_step() < t; }; };
  if (pop > 0.0) step_under_drag(sim, 0.1 * pop, before(pop));
  // Then one window at a time under the weak drag: Z and K/|U| at its end against the
  // previous window's.
  const double weak = criterion.drag_contact_times * t_contact;
  double z_prev = -1.0;
  r.stop_reason = "cap";
  for (int k = 1;; ++k) {
    const double t_end = std::min(cap, sim.time() + window);
    step_under_drag(sim, weak, before(t_end));
    const Diagnostics d = sim.diagnostics();
    const double z = coordination_of(d.contact_count, n);
    const double kin = (d.kinetic_energy + d.rotational_energy) / std::max(std::fabs(d.gravitational_energy), 1e-300);
    r.coordination = z;
    r.previous_coordination = z_prev;
    r.kinetic_to_potential = kin;
    r.max_overlap = d.max_overlap_fraction;
    r.mean_overlap = d.mean_overlap_fraction;
    if (z_prev >= 0.0) {
      const bool z_level = std::fabs(z - z_prev) <= criterion.coordination_tolerance * std::max(z, 1e-300);
      if (z_level && kin <= criterion.kinetic_ratio) {
        r.stop_reason = "levelled";
        break;
      }
    }
    if (t_end >= cap - 0.5 * sim.time_step()) break;
    z_prev = z;
  }
  r.steps = sim.step_count();
  r.duration = sim.time();
  r.contact_times = sim.time() / t_contact;

  // The contact list and its histories, and the stiffness and step they were made with.
  out.contacts = sim.contact_state();
  out.time_step = sim.time_step();
  out.k_N = sim.material().k_N;
  out.k_S = sim.material().k_S;
  out.effective_modulus = sim.material().effective_modulus;
  out.cohesion = sim.material().input.cohesion;
  const ContactHistory& h = out.contacts.history;
  for (std::size_t k = 0; k < h.sx.size(); ++k)
    if (h.sx[k] != 0.0 || h.sy[k] != 0.0 || h.sz[k] != 0.0) ++r.histories;

  // At rest, with the centre of mass where it was.
  out.particles = sim.particles();
  ParticleArrays& p = out.particles;
  for (auto* v : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) std::fill(v->begin(), v->end(), 0.0);
  double c1[3], zero[3] = {0.0, 0.0, 0.0};
  p.centre_of_mass(c1);
  const double shift[3] = {c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]};
  p.shift(shift, zero);
  r.radius_change = second_moment_radius(p) / radius_before - 1.0;
  return out;
}

Simulation simulation_from_start(const SettledStart& start, MaterialParameters material,
                                 SimulationOptions options,
                                 std::vector<std::shared_ptr<const ExternalField>> fields) {
  // The settled stiffness and step win over re-derivation (the settle moved the spheres,
  // and the escape speed that sets k_N with them), as in a checkpoint restart.
  material.k_N = start.k_N;
  material.k_S = start.k_S;
  material.effective_modulus = start.effective_modulus;
  options.time_step = start.time_step;
  Simulation sim(start.particles, std::move(material), std::move(options));
  for (auto& f : fields) sim.add_external_field(std::move(f));
  if (start.cohesion > 0.0 && start.cohesion != sim.material().input.cohesion) sim.set_cohesion(start.cohesion);
  sim.restore_contact_state(start.contacts);
  return sim;
}

}  // namespace tidalfrag::dem
