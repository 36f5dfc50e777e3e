#pragma once
// Rubble-pile builder (docs/model.md section 3, paper Methods): N spheres with radii from a
// power law dN/dr ~ r^index (index -3, r_max/r_min = radius_ratio), placed at random
// in a loose sphere, settled under their own gravity with a velocity drag until the
// kinetic energy and the overlaps settle, then scaled so that the body radius is R_p
// and the bulk density rho_p, and relaxed again. Reproducible from the seed
// (GSL mt19937).
#include <cstdint>
#include <functional>
#include <string>

#include "dem/engine/material.hpp"
#include "dem/engine/particles.hpp"
#include "dem/engine/simulation.hpp"
#include "core/choice.hpp"

namespace tidalfrag::dem {

// How size_index is read. The paper's "d ln N / d ln S = -3" (Methods) does not say
// whether N counts the spheres per size interval or those larger than S:
//   differential: dN/dr ~ r^index (the default, and pkdgrav's usual reading);
//   cumulative:   N(>r) ~ r^index, i.e. dN/dr ~ r^(index - 1), truncated to [r_min, r_max].
enum class SizeLaw { differential, cumulative };
// The differential index dN/dr ~ r^k the radii are drawn with.
double differential_size_index(double size_index, SizeLaw law);

struct AggregateSpec {
  std::size_t count = 20000;
  double radius_ratio = 3.0;     // r_max / r_min
  double size_index = -3.0;      // d ln N / d ln r, read as size_law says
  SizeLaw size_law = SizeLaw::differential;
  double body_radius = 100.0;    // R_p (m)
  double bulk_density = 2000.0;  // rho_p (kg/m^3)
  std::uint64_t seed = 1;
  double initial_packing = 0.30;  // volume fraction of the random placement
  double packing_guess = 0.60;    // to size the particles before settling
  // Settling: drag time and time limit in units of the free-fall time
  // sqrt(3 pi / (32 G rho_p)); at rest when the kinetic energy is below
  // rest_tolerance |U| and the largest overlap has changed by < 1% over a check.
  // 1e-8 |U| is an rms speed of ~1e-4 of the escape speed. It sits a decade above the
  // settling's own noise floor: at N = 20,000 with gravity every 5 steps K/|U| hovers at
  // 0.6-2.4e-9 for minutes (docs/performance.md, "Settled piles"), so a tolerance of
  // 1e-10 was met only when two checks happened to fall below it.
  double drag_time = 0.25;
  double time_limit = 30.0;
  double rest_tolerance = 1e-8;
  // The collapse (first settle, before the rescale to R_p) needs no rest to round-off:
  // the rescale changes every weight and the second settle brings the pile to
  // rest_tolerance. It ends at collapse_rest_tolerance, and refreshes gravity only
  // every collapse_gravity_interval contact steps (multi-rate, r-RESPA; the second
  // settle uses the scene's integration.gravity_interval).
  double collapse_rest_tolerance = 1e-6;
  int collapse_gravity_interval = 10;
  // Settling stiffness (when material.k_N = 0): the weight at the centre of a uniform
  // sphere, pressure (2 pi/3) G rho_p^2 R_p^2 on a cross-section pi r_max^2, compresses
  // a contact by static_overlap_fraction of the smallest radius.
  double static_overlap_fraction = 0.002;
  double steps_per_contact = 20.0;
};

struct AggregateResult {
  ParticleArrays particles;      // centre of mass at the origin, at rest
  double particle_density = 0;   // kg/m^3
  double body_radius = 0;        // m, uniform-sphere radius from the second moment
  double bulk_density = 0;       // kg/m^3, M / (4/3 pi body_radius^3)
  double max_overlap_fraction = 0;
  double kinetic_to_potential = 0;  // at the end of settling (before zeroing velocities)
  double settle_time = 0;           // s of simulated settling
  std::uint64_t steps = 0;
  bool settled = false;
};

// Radii only (for tests of the distribution): count draws, sorted descending, with
// r_min = 1, from dN/dr ~ r^index. The builder's radii are these, scaled, for
// index = differential_size_index(spec.size_index, spec.size_law) and the same seed.
std::vector<double> draw_power_law_radii(std::size_t count, double radius_ratio, double index,
                                         std::uint64_t seed);

// Equivalent uniform-sphere radius: sum m (|x - c|^2 + 3/5 r^2) = 3/5 M R^2.
double second_moment_radius(const ParticleArrays& p);

// Builds and settles the aggregate. `material` and `options` supply the contact model
// and integration for settling (gravity is forced on). Progress is reported via log.
AggregateResult build_aggregate(const AggregateSpec& spec, MaterialParameters material,
                                SimulationOptions options);

// The collapse phase's engine options: the integration's, with gravity refreshed every
// collapse_gravity_interval steps at least.
SimulationOptions collapse_options(const AggregateSpec& spec, SimulationOptions options);

// An upper bound on the builder's steps, before it runs: both settling phases to their
// time limits (the collapse time_limit free-fall times, the rest max(3, 0.2 time_limit))
// at the step the builder will take, from the radii it will draw and the settling
// stiffness it derives (or the given k_N).
struct AggregateStepBound {
  double collapse_steps = 0.0;
  double rest_steps = 0.0;
  double time_step = 0.0;  // s
  double total() const { return collapse_steps + rest_steps; }
};
AggregateStepBound aggregate_step_bound(const AggregateSpec& spec, const MaterialParameters& material,
                                        const SimulationOptions& options);

}  // namespace tidalfrag::dem

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dem::SizeLaw> {
  static constexpr std::pair<dem::SizeLaw, const char*> entries[] = {{dem::SizeLaw::differential, "differential"},
                                                                     {dem::SizeLaw::cumulative, "cumulative"}};
};
