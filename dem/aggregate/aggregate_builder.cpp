#include "dem/aggregate/aggregate_builder.hpp"

#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "core/constants.hpp"
#include "core/number_format.hpp"
#include "core/gsl_handles.hpp"
#include "core/log.hpp"

namespace tidalfrag::dem {
namespace {

using Rng = GslRng;  // core/gsl_handles.hpp

Rng make_rng(std::uint64_t seed) {
  Rng r(gsl_rng_alloc(gsl_rng_mt19937));
  if (!r) throw std::runtime_error("aggregate builder: gsl_rng_alloc failed");
  gsl_rng_set(r.get(), static_cast<unsigned long>(seed));
  return r;
}

// Inverse CDF of dN/dr ~ r^index on [1, ratio].
double power_law_radius(double u, double ratio, double index) {
  const double a = index + 1.0;
  if (std::fabs(a) < 1e-12) return std::exp(u * std::log(ratio));
  return std::pow(1.0 + u * (std::pow(ratio, a) - 1.0), 1.0 / a);
}

std::uint64_t spread_bits(std::uint64_t v) {  // 21 bits -> every third bit
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// Reorders particles along a Morton curve so neighbours sit close in memory.
void morton_sort(ParticleArrays& p) {
  const std::size_t n = p.size();
  if (n < 2) return;
  double lo[3] = {p.x[0], p.y[0], p.z[0]}, hi[3] = {p.x[0], p.y[0], p.z[0]};
  for (std::size_t i = 0; i < n; ++i) {
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300});
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    std::uint64_t q[3];
    for (int a = 0; a < 3; ++a) q[a] = static_cast<std::uint64_t>((c[a] - lo[a]) / span * 2097151.0);
    code[i] = spread_bits(q[0]) | spread_bits(q[1]) << 1 | spread_bits(q[2]) << 2;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return code[a] < code[b]; });
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.radius, &p.mass, &p.inertia}) {
    std::vector<double> tmp(n);
    for (std::size_t k = 0; k < n; ++k) tmp[k] = (*v)[order[k]];
    *v = std::move(tmp);
  }
}

// Random sequential addition, largest first, of non-overlapping spheres into a sphere
// of radius R (uniform hash grid of cell 2 r_max for the overlap test).
void place_randomly(ParticleArrays& p, const std::vector<double>& radii, double R, gsl_rng* rng) {
  const double h = 2.0 * radii.front();
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  auto key = [&](long ix, long iy, long iz) {
    return (static_cast<std::uint64_t>(ix + (1 << 20)) << 42) |
           (static_cast<std::uint64_t>(iy + (1 << 20)) << 21) | static_cast<std::uint64_t>(iz + (1 << 20));
  };
  for (double r : radii) {
    const double reach = R - r;
    if (reach <= 0.0) throw std::runtime_error("aggregate builder: a particle is larger than the placement sphere");
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const double c[3] = {(2.0 * gsl_rng_uniform(rng) - 1.0) * reach, (2.0 * gsl_rng_uniform(rng) - 1.0) * reach,
                           (2.0 * gsl_rng_uniform(rng) - 1.0) * reach};
      if (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] > reach * reach) continue;
      const long ix = std::lround(std::floor(c[0] / h)), iy = std::lround(std::floor(c[1] / h)),
                 iz = std::lround(std::floor(c[2] / h));
      bool free = true;
      for (long dx = -1; dx <= 1 && free; ++dx)
        for (long dy = -1; dy <= 1 && free; ++dy)
          for (long dz = -1; dz <= 1 && free; ++dz) {
            const auto it = grid.find(key(ix + dx, iy + dy, iz + dz));
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second) {
              const double ex = p.x[j] - c[0], ey = p.y[j] - c[1], ez = p.z[j] - c[2];
              const double s = p.radius[j] + r;
              if (ex * ex + ey * ey + ez * ez < s * s) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      grid[key(ix, iy, iz)].push_back(static_cast<std::uint32_t>(p.size()));
      p.add_sphere(c[0], c[1], c[2], r, 1.0);
      placed = true;
    }
    if (!placed)
      throw std::runtime_error("aggregate builder: random placement jammed; lower initial_packing");
  }
}

void set_density(ParticleArrays& p, double density) {
  for (std::size_t i = 0; i < p.size(); ++i)
    p.mass[i] = density * 4.0 / 3.0 * constants::pi * p.radius[i] * p.radius[i] * p.radius[i];
  p.set_uniform_sphere_inertia();
}

double kinetic_energy(const ParticleArrays& p) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) +
         0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  return e;
}

void scale_about_centre(ParticleArrays& p, double s) {
  double c[3];
  p.centre_of_mass(c);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = c[0] + s * (p.x[i] - c[0]);
    p.y[i] = c[1] + s * (p.y[i] - c[1]);
    p.z[i] = c[2] + s * (p.z[i] - c[2]);
    p.radius[i] *= s;
  }
}

struct SettleOutcome {
  ParticleArrays particles;
  double ratio = 0, time = 0, max_overlap = 0;
  std::uint64_t steps = 0;
  bool settled = false;
};

// Gravity plus a velocity drag exp(-dt/tau) until K < tolerance |U| at two checks in
// a row with the largest overlap steady.
SettleOutcome settle(const std::string& phase, ParticleArrays p, const MaterialParameters& material,
                     const SimulationOptions& options, double drag_time, double time_limit, double tolerance,
                     double potential_scale) {
  Simulation sim(std::move(p), material, options);
  const std::uint64_t check_every = 50;
  const std::uint64_t first_step = sim.step_count();
  int quiet_checks = 0;
  double last_overlap = -1.0;
  SettleOutcome out;
  ProgressReporter progress("aggregate " + phase, 10.0);
  // Every check_every steps: at rest when K < tolerance |U| at two checks in a row with
  // the largest overlap steady.
  const auto settled_now = [&](const Simulation& s) {
    const double ratio = kinetic_energy(s.particles()) / potential_scale;
    const double overlap = s.quick_diagnostics().max_overlap_fraction;
    const bool steady = last_overlap >= 0.0 && std::fabs(overlap - last_overlap) < 1e-2 * std::max(overlap, 1e-6);
    quiet_checks = (ratio < tolerance && steady) ? quiet_checks + 1 : 0;
    last_overlap = overlap;
    progress.update((s.time() - options.start_time) / time_limit,
                    "K/|U|=" + readable_number(ratio) + " max overlap=" + readable_number(100 * overlap) + "%");
    out.ratio = ratio;
    return quiet_checks >= 2;
  };
  step_under_drag(sim, drag_time, [&](const Simulation& s) {
    if (s.step_count() != first_step && s.step_count() % check_every == 0 && settled_now(s)) {
      out.settled = true;
      return false;
    }
    return s.time() - options.start_time < time_limit;
  });
  progress.finish();
  out.time = sim.time() - options.start_time;
  out.steps = sim.step_count();
  out.max_overlap = sim.quick_diagnostics().max_overlap_fraction;
  out.particles = sim.particles();
  return out;
}

// The rest phase's time limit, in free-fall times.
double rest_time_limit(const AggregateSpec& spec) { return std::max(3.0, 0.2 * spec.time_limit); }

}  // namespace

SimulationOptions collapse_options(const AggregateSpec& spec, SimulationOptions options) {
  options.gravity_interval = std::max(options.gravity_interval, spec.collapse_gravity_interval);
  return options;
}

double differential_size_index(double size_index, SizeLaw law) {
  // N(>r) ~ r^q  =>  dN/dr = -dN(>r)/dr ~ r^(q - 1).
  return law == SizeLaw::cumulative ? size_index - 1.0 : size_index;
}

namespace {

// Calls `use(r)` for each of the `count` radii of dN/dr ~ r^index on [1, radius_ratio]
// drawn from `seed`, in draw order: the one sequence the builder and its step bound share.
template <typename Use>
void for_each_power_law_radius(std::size_t count, double radius_ratio, double index, std::uint64_t seed, Use use) {
  Rng rng = make_rng(seed);
  for (std::size_t k = 0; k < count; ++k) use(power_law_radius(gsl_rng_uniform(rng.get()), radius_ratio, index));
}

}  // namespace

std::vector<double> draw_power_law_radii(std::size_t count, double radius_ratio, double index,
                                         std::uint64_t seed) {
  std::vector<double> r;
  r.reserve(count);
  for_each_power_law_radius(count, radius_ratio, index, seed, [&](double v) { r.push_back(v); });
  std::sort(r.begin(), r.end(), std::greater<double>());
  return r;
}

AggregateStepBound aggregate_step_bound(const AggregateSpec& spec, const MaterialParameters& material,
                                        const SimulationOptions& options) {
  const double R = spec.body_radius, rho = spec.bulk_density;
  // The builder's radii in one pass, neither stored nor sorted (a budget refusal of a
  // huge pile must come at once).
  double volume = 0.0, largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for_each_power_law_radius(spec.count, spec.radius_ratio, differential_size_index(spec.size_index, spec.size_law),
                            spec.seed, [&](double r) {
                              volume += r * r * r;
                              largest = std::max(largest, r);
                              smallest = std::min(smallest, r);
                            });
  const double scale = std::cbrt(spec.packing_guess * R * R * R / volume);
  const double rmax = largest * scale, rmin = smallest * scale;
  // The lightest and the heaviest sphere, as the builder sizes them before settling.
  ParticleArrays pair;
  pair.resize(2);
  pair.radius = {rmin, rmax};
  pair.x = {-2.0 * R, 2.0 * R};
  set_density(pair, rho / spec.packing_guess);
  MaterialParameters m = material;
  if (!(m.k_N > 0.0)) {  // the settling stiffness of build_aggregate
    const double central_pressure = 2.0 * constants::pi / 3.0 * constants::G * rho * rho * R * R;
    m.k_N = central_pressure * constants::pi * rmax * rmax / (spec.static_overlap_fraction * rmin);
  }
  AggregateStepBound b;
  b.time_step = resolve_time_step(options.time_step, spec.steps_per_contact, resolve_material(m, pair));
  const double t_ff = std::sqrt(3.0 * constants::pi / (32.0 * constants::G * rho));
  b.collapse_steps = spec.time_limit * t_ff / b.time_step;
  b.rest_steps = rest_time_limit(spec) * t_ff / b.time_step;
  return b;
}

double second_moment_radius(const ParticleArrays& p) {
  double c[3];
  p.centre_of_mass(c);
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double ex = p.x[i] - c[0], ey = p.y[i] - c[1], ez = p.z[i] - c[2];
    s += p.mass[i] * (ex * ex + ey * ey + ez * ez + 0.6 * p.radius[i] * p.radius[i]);
  }
  return std::sqrt(s / (0.6 * p.total_mass()));
}

AggregateResult build_aggregate(const AggregateSpec& spec, MaterialParameters material,
                                SimulationOptions options) {
  if (spec.count < 2) throw std::invalid_argument("aggregate: count must be >= 2");
  if (!(spec.radius_ratio >= 1.0)) throw std::invalid_argument("aggregate: radius_ratio must be >= 1");
  if (!(spec.initial_packing > 0.0 && spec.initial_packing < spec.packing_guess && spec.packing_guess < 0.75))
    throw std::invalid_argument("aggregate: need 0 < initial_packing < packing_guess < 0.75");
  const double R = spec.body_radius, rho = spec.bulk_density;
  Rng rng = make_rng(spec.seed);
  std::vector<double> radii(spec.count);
  const double index = differential_size_index(spec.size_index, spec.size_law);
  for (double& v : radii) v = power_law_radius(gsl_rng_uniform(rng.get()), spec.radius_ratio, index);
  std::sort(radii.begin(), radii.end(), std::greater<double>());
  double volume = 0.0;
  for (double r : radii) volume += r * r * r;
  const double scale = std::cbrt(spec.packing_guess * R * R * R / volume);
  for (double& r : radii) r *= scale;

  ParticleArrays p;
  place_randomly(p, radii, R * std::cbrt(spec.packing_guess / spec.initial_packing), rng.get());
  morton_sort(p);
  double particle_density = rho / spec.packing_guess;
  set_density(p, particle_density);

  const bool derive_k = !(material.k_N > 0.0);
  auto settling_stiffness = [&](const ParticleArrays& q) {
    const auto [rmin, rmax] = std::minmax_element(q.radius.begin(), q.radius.end());
    const double central_pressure = 2.0 * constants::pi / 3.0 * constants::G * rho * rho * R * R;
    return central_pressure * constants::pi * (*rmax) * (*rmax) / (spec.static_overlap_fraction * (*rmin));
  };
  options.effects.add(DemEffect::self_gravity);
  if (options.gravity == "none") options.gravity = "tree";
  if (!(options.time_step > 0.0)) options.steps_per_contact = spec.steps_per_contact;
  // Collapse speeds are far above the final rest state: warn only at 10%.
  options.overlap_warning = std::max(options.overlap_warning, 0.10);
  options.overlap_abort = std::max(options.overlap_abort, 0.30);
  const double t_ff = std::sqrt(3.0 * constants::pi / (32.0 * constants::G * rho));
  const double mass = rho * 4.0 / 3.0 * constants::pi * R * R * R;
  const double potential = 0.6 * constants::G * mass * mass / R;  // |U| of a uniform sphere

  if (derive_k) material.k_N = settling_stiffness(p);
  log::info("aggregate: " + std::to_string(spec.count) + " spheres, r " + readable_number(radii.back()) + " .. " +
            readable_number(radii.front()) + " m, free-fall time " + readable_number(t_ff) + " s, k_N " +
            readable_number(material.k_N) + " N/m");
  const SimulationOptions collapse = collapse_options(spec, options);
  SettleOutcome first = settle("collapse", std::move(p), material, collapse, spec.drag_time * t_ff, spec.time_limit * t_ff,
                               std::max(spec.collapse_rest_tolerance, spec.rest_tolerance), potential);

  // Scale lengths to R_p (overlap fractions are unchanged) and the density to rho_p,
  // then let the pile adjust to its new weight.
  ParticleArrays q = std::move(first.particles);
  for (auto* v : {&q.vx, &q.vy, &q.vz, &q.wx, &q.wy, &q.wz}) std::fill(v->begin(), v->end(), 0.0);
  scale_about_centre(q, R / second_moment_radius(q));
  double sum_volume = 0.0;
  for (double r : q.radius) sum_volume += 4.0 / 3.0 * constants::pi * r * r * r;
  particle_density = rho * (4.0 / 3.0 * constants::pi * R * R * R) / sum_volume;
  set_density(q, particle_density);
  if (derive_k) material.k_N = settling_stiffness(q);
  options.start_time = 0.0;
  SettleOutcome second = settle("rest", std::move(q), material, options, spec.drag_time * t_ff,
                                rest_time_limit(spec) * t_ff, spec.rest_tolerance, potential);

  AggregateResult out;
  out.particles = std::move(second.particles);
  ParticleArrays& f = out.particles;
  // Final geometric touch-up (a pure rescale keeps every overlap fraction).
  scale_about_centre(f, R / second_moment_radius(f));
  sum_volume = 0.0;
  for (double r : f.radius) sum_volume += 4.0 / 3.0 * constants::pi * r * r * r;
  particle_density = rho * (4.0 / 3.0 * constants::pi * R * R * R) / sum_volume;
  set_density(f, particle_density);
  double c[3], v[3];
  f.centre_of_mass(c);
  v[0] = v[1] = v[2] = 0.0;
  f.shift(c, v);
  for (auto* a : {&f.vx, &f.vy, &f.vz, &f.wx, &f.wy, &f.wz}) std::fill(a->begin(), a->end(), 0.0);
  out.particle_density = particle_density;
  out.body_radius = second_moment_radius(f);
  out.bulk_density = f.total_mass() / (4.0 / 3.0 * constants::pi * std::pow(out.body_radius, 3));
  out.max_overlap_fraction = second.max_overlap;
  out.kinetic_to_potential = second.ratio;
  out.settle_time = first.time + second.time;
  out.steps = first.steps + second.steps;
  out.settled = first.settled && second.settled;
  log::info("aggregate: collapse " + readable_number(first.time / t_ff) + " t_ff, rest " +
            readable_number(second.time / t_ff) + " t_ff, " + std::to_string(out.steps) + " steps");
  if (!out.settled)
    log::warn("aggregate: not at rest within the time limit (K/|U| = " + readable_number(second.ratio) +
              "); raise time_limit or drag");
  return out;
}

}  // namespace tidalfrag::dem
