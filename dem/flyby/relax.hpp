#pragma once
// Re-equilibrating a settled pile under another contact law. The aggregate is settled
// with a soft spring (fast settling); the flyby's k_N (1% overlap at the escape speed)
// is ~10^2 times stiffer, so the settled overlaps would store ~10^2 times their static
// energy, comparable to the binding energy, and the pile would pop. A short damped run
// at the new k_N, with gravity and no tide, lets each contact relax to the overlap the
// new spring carries (an expansion of a few 1e-3 of the radius, on the sound-crossing
// time, a few contact times), then the pile is put back at rest.
#include "dem/engine/material.hpp"
#include "dem/engine/particles.hpp"
#include "dem/engine/simulation.hpp"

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

// --- the jammed start of a flyby -------------------------------------------------------
//
// The pile is settled again at the flyby's k_N until its coordination number and
// kinetic energy have levelled off, and the flyby starts from that state with its
// contact histories (tangential, rolling and twisting springs) rather than from bare
// positions. Two phases: first the pop, `pop_contact_times` with a strong drag
// (e-folding a tenth of that), which takes out the energy the stiffer spring finds in
// the settled overlaps (~10^2 times their static energy, comparable to the binding
// energy; without it the pile boils, measured K/|U| 1e-2 and 1.4% expansion at
// N = 2,000); then windows under a weak drag (e-folding `drag_contact_times`), weak
// enough that gravity can pull the pile, pushed apart by a few 1e-4 of its radius,
// back into contact (the strong drag alone holds it apart for about a free-fall time:
// the loss of contacts seen with relax_under_contact_law).
#include <memory>
#include <string>

#include "core/config.hpp"
#include "dem/engine/contact_engine.hpp"

namespace tidalfrag::dem {

struct SettleCriterion {
  double pop_contact_times = 200.0;     // first phase, strong drag (e-folding a tenth)
  double drag_contact_times = 50.0;     // e-folding time of the weak drag afterwards
  double window_contact_times = 50.0;   // one measurement window
  double max_contact_times = 3000.0;    // the cap, both phases
  double coordination_tolerance = 0.02; // |Z_k - Z_{k-1}| <= tol Z_k between windows ...
  double kinetic_ratio = 1e-6;          // ... and K/|U| at or below this: levelled off
};

// Reads the flyby's `relax:` section (docs/scene_flyby.md); `enabled` is set false by
// `relax: {enabled: false}`.
SettleCriterion read_settle_criterion(ConfigNode node, bool* enabled);

struct StartReport {
  std::uint64_t steps = 0;
  double duration = 0.0;                // s simulated
  double contact_times = 0.0;           // duration / contact time
  std::string stop_reason;              // "levelled" or "cap"
  double stored_coordination = 0.0;     // 2 contacts / N of the pile as stored, before
  double coordination = 0.0;            // 2 contacts / N at the start of the flyby
  double previous_coordination = 0.0;   // the same one window earlier
  double max_overlap = 0.0;             // of the smaller radius, at the start
  double mean_overlap = 0.0;
  double kinetic_to_potential = 0.0;    // (K + K_rot)/|U| before velocities are zeroed
  double radius_change = 0.0;           // relative change of the second-moment radius
  std::size_t histories = 0;            // pairs with a non-zero tangential spring
};

// A settled pile at rest (velocities and spins zero, centre of mass where it was) with
// the contact list's pairs and their histories.
struct SettledStart {
  ParticleArrays particles;
  ContactState contacts;  // the settled contact list and its histories
  double time_step = 0.0, k_N = 0.0, k_S = 0.0, cohesion = 0.0;
  double effective_modulus = 0.0;  // Pa, the Hertz law's E* (0 under the linear law)
  StartReport report;
};

// Settles `pile` at `material` (no external field) until the criterion holds or the
// cap is reached.
SettledStart settle_for_flyby(ParticleArrays pile, const MaterialParameters& material,
                              SimulationOptions options, const SettleCriterion& criterion);

// The flyby's simulation at clock `options.start_time`, built from the settled start
// with its contact histories and the settled stiffness and step; `fields` are attached
// as in Simulation::read_checkpoint.
Simulation simulation_from_start(const SettledStart& start, MaterialParameters material,
                                 SimulationOptions options,
                                 std::vector<std::shared_ptr<const ExternalField>> fields);

}  // namespace tidalfrag::dem
