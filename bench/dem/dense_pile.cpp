#include "dense_pile.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "core/constants.hpp"
#include "dem/aggregate/aggregate_builder.hpp"
#include "dem/engine/material.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/engine/simulation.hpp"

namespace tidalfrag::bench {
namespace {

using dem::ParticleArrays;
constexpr double kMinRadius = 1.5;        // m (the 20,000-sphere paper pile: 1.5-4.5 m)
constexpr double kBulkDensity = 2000.0;   // kg/m^3 (paper)
constexpr double kJammedPacking = 0.62;   // random close packing of a 1:3 power law, to size the grains
constexpr double kLoosePacking = 0.40;    // random sequential placement
constexpr char kMagic[8] = {'T', 'F', 'D', 'E', 'N', 'S', 'E', '2'};

// The interior field of a uniform sphere, a = -s r, with an adjustable strength s (1/s^2).
class CentralField : public dem::ExternalField {
 public:
  explicit CentralField(double s) : s_(s) {}
  void set_strength(double s) { s_ = s; }
  void add_accelerations(double, const ParticleArrays& p, const std::uint32_t*, double* ax, double* ay, double* az) const override {
    for (std::size_t i = 0; i < p.size(); ++i) {
      ax[i] -= s_ * p.x[i];
      ay[i] -= s_ * p.y[i];
      az[i] -= s_ * p.z[i];
    }
  }
  double potential_energy(double, const ParticleArrays& p) const override {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * s_ * p.mass[i] * (p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
    return e;
  }

 private:
  double s_;
};

// Random sequential placement without overlaps, largest first, in a sphere of radius
// `reach`; the sphere grows by 1% whenever a grain finds no room in 4,000 tries.
ParticleArrays place_loose(const std::vector<double>& radii, double reach, double density, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double cell = 2.0 * radii.front();
  auto key = [&](double x, double y, double z) {
    const auto c = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell)) + (1 << 20); };
    return (static_cast<std::uint64_t>(c(x)) << 42) | (static_cast<std::uint64_t>(c(y)) << 21) | static_cast<std::uint64_t>(c(z));
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  ParticleArrays p;
  for (double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt == 4000) {
        reach *= 1.01;
        attempt = 0;
      }
      const double x = u(rng) * (reach - r), y = u(rng) * (reach - r), z = u(rng) * (reach - r);
      if (x * x + y * y + z * z > (reach - r) * (reach - r)) continue;
      bool free = true;
      for (int dx = -1; dx <= 1 && free; ++dx)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dz = -1; dz <= 1 && free; ++dz) {
            const auto it = grid.find(key(x + dx * cell, y + dy * cell, z + dz * cell));
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second) {
              const double ex = p.x[j] - x, ey = p.y[j] - y, ez = p.z[j] - z, s = p.radius[j] + r;
              if (ex * ex + ey * ey + ez * ez < s * s) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      grid[key(x, y, z)].push_back(static_cast<std::uint32_t>(p.size()));
      p.add_sphere(x, y, z, r, density * 4.0 / 3.0 * constants::pi * r * r * r);
      break;
    }
  }
  p.set_uniform_sphere_inertia();
  return p;
}

dem::MaterialParameters flyby_material() {
  dem::MaterialParameters m;
  dem::apply_friction_preset(m, dem::FrictionPreset::phi35);
  return m;
}

double max_speed(const ParticleArrays& p) {
  double v2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return std::sqrt(v2);
}

void write_cache(const std::filesystem::path& path, const DensePile& pile) {
  std::filesystem::create_directories(path.parent_path());
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    const std::uint64_t n = pile.released.size();
    f.write(kMagic, sizeof kMagic);
    f.write(reinterpret_cast<const char*>(&n), sizeof n);
    f.write(reinterpret_cast<const char*>(&pile.confining_strength), sizeof(double));
    const ParticleArrays &p = pile.released, &c = pile.confined;
    for (const auto* v : {&p.x, &p.y, &p.z, &p.radius, &p.mass, &c.x, &c.y, &c.z})
      f.write(reinterpret_cast<const char*>(v->data()), static_cast<std::streamsize>(n * sizeof(double)));
    if (!f) throw std::runtime_error("dense pile: cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

bool read_cache(const std::filesystem::path& path, std::size_t count, DensePile& pile) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  char magic[8];
  std::uint64_t n = 0;
  f.read(magic, sizeof magic);
  f.read(reinterpret_cast<char*>(&n), sizeof n);
  f.read(reinterpret_cast<char*>(&pile.confining_strength), sizeof(double));
  if (!f || !std::equal(magic, magic + 8, kMagic) || n != count) return false;
  ParticleArrays &p = pile.released, &c = pile.confined;
  p.resize(n);
  c.resize(n);
  for (auto* v : {&p.x, &p.y, &p.z, &p.radius, &p.mass, &c.x, &c.y, &c.z})
    f.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(n * sizeof(double)));
  if (!f) return false;
  c.radius = p.radius;
  c.mass = p.mass;
  p.set_uniform_sphere_inertia();
  c.set_uniform_sphere_inertia();
  return true;
}

double coordination(const ParticleArrays& pile, int threads) {
  dem::SimulationOptions o;
  o.effects = {};
  o.gravity = "none";
  o.threads = threads;
  dem::Simulation probe(pile, flyby_material(), o);
  return 2.0 * static_cast<double>(probe.quick_diagnostics().contact_count) / static_cast<double>(pile.size());
}

}  // namespace

DensePile dense_pile(std::size_t count, std::uint64_t seed, int threads, const std::filesystem::path& cache_dir,
                     DensePileReport* report) {
  DensePileReport rep;
  const auto path = cache_dir / ("dense_pile_N" + std::to_string(count) + "_seed" + std::to_string(seed) + ".bin");
  rep.path = path.string();
  DensePile out;
  ParticleArrays pile;
  const auto start = std::chrono::steady_clock::now();
  if (read_cache(path, count, out)) {
    rep.from_cache = true;
  } else {
    std::vector<double> radii = dem::draw_power_law_radii(count, 3.0, -3.0, seed);  // r_min = 1, descending
    double volume = 0.0;
    for (double& r : radii) {
      r *= kMinRadius;
      volume += 4.0 / 3.0 * constants::pi * r * r * r;
    }
    const double R = std::cbrt(volume / kJammedPacking / (4.0 / 3.0 * constants::pi));
    const double density = kBulkDensity / kJammedPacking;
    pile = place_loose(radii, R * std::cbrt(kJammedPacking / kLoosePacking), density, seed);

    // The flyby's k_N: 1% overlap at the escape speed of the jammed pile (its extent R).
    ParticleArrays final_size = pile;
    const double shrink = R / (std::cbrt(kJammedPacking / kLoosePacking) * R);
    for (std::size_t i = 0; i < final_size.size(); ++i) {
      final_size.x[i] *= shrink;
      final_size.y[i] *= shrink;
      final_size.z[i] *= shrink;
    }
    dem::MaterialParameters frictionless = flyby_material();
    frictionless.k_N = dem::resolve_material(flyby_material(), final_size).k_N;

    // Frictionless collapse: the field a = -s r with s = 5.5e-4 /s^2 (about 1,000 times
    // the pile's own mean gravity, G M / R^3 = 5.6e-7 /s^2 at 2000 kg/m^3), drag time
    // 10 s: the overdamped collapse e-folds in 1 / (s tau) = 180 s whatever the pile's
    // size, grains arriving at s R tau (0.2 m/s at R = 36 m, 0.55 m/s at 100 m: a few %
    // overlap at the flyby's k_N, which scales with R^2); 60 s, then 40 s with a 1 s
    // drag, which stops the flow.
    const double strength = 5.5e-4;
    auto field = std::make_shared<CentralField>(strength);
    dem::SimulationOptions o;
    o.effects = {};
    o.gravity = "none";
    o.threads = threads;
    o.overlap_warning = 0.2;
    {
      dem::Simulation sim(std::move(pile), frictionless, o);
      sim.add_external_field(field);
      const double flow = std::exp(-sim.time_step() / 10.0), stop = std::exp(-sim.time_step() / 1.0);
      while (sim.time() < 100.0) {
        sim.step();
        sim.damp_velocities(sim.time() < 60.0 ? flow : stop);
      }
      rep.steps += sim.step_count();
      const dem::Diagnostics d = sim.quick_diagnostics();
      std::fprintf(stderr, "#   collapse: %.0f s, %llu steps, max speed %.2e m/s, coordination %.2f, max overlap %.2e\n",
                   sim.time(), static_cast<unsigned long long>(sim.step_count()), max_speed(sim.particles()),
                   2.0 * static_cast<double>(d.contact_count) / static_cast<double>(count), d.max_overlap_fraction);
      pile = sim.particles();
      out.confined = pile;
      for (auto* v : {&out.confined.vx, &out.confined.vy, &out.confined.vz})
        std::fill(v->begin(), v->end(), 0.0);
      out.confining_strength = strength;
    }
    // Quasi-static unloading, still frictionless (a frictionless packing keeps its
    // isostatic contact network down to zero pressure when unloaded slowly): self-gravity
    // on, the field ramped to zero over 20 s with a 1 s drag, 10 s held with a 0.2 s drag
    // (about the contact time: it stops the vibrations the unloading leaves), then the relax at the
    // flyby's own (derived) k_N. Friction, rolling and twisting come on in the runs that
    // use the pile (their springs start unstretched, so the pile stays at rest).
    o.effects = {dem::DemEffect::self_gravity};
    o.gravity = "tree";
    o.gravity_interval = 20;
    {
      dem::Simulation sim(std::move(pile), frictionless, o);
      sim.add_external_field(field);
      const double ramp = 20.0, hold = 10.0;
      const double factor = std::exp(-sim.time_step() / 1.0), quench = std::exp(-sim.time_step() / 0.2);
      while (sim.time() < ramp + hold) {
        field->set_strength(strength * std::max(0.0, 1.0 - sim.time() / ramp));
        sim.step();
        sim.damp_velocities(sim.time() < ramp ? factor : quench);
      }
      rep.steps += sim.step_count();
      const dem::Diagnostics d = sim.quick_diagnostics();
      std::fprintf(stderr, "#   unload: max speed %.2e m/s, coordination %.2f, max overlap %.2e\n", max_speed(sim.particles()),
                   2.0 * static_cast<double>(d.contact_count) / static_cast<double>(count), d.max_overlap_fraction);
      pile = sim.particles();
    }
    frictionless.k_N = 0.0;  // derived from the final pile, as the flyby derives it
    frictionless.mu_S = 0.0;
    // Quench at the final k_N: 30 s with a 0.1 s drag (below the contact time, so the
    // vibrations die within a few contact times and the contacts settle at rest).
    {
      dem::Simulation sim(std::move(pile), frictionless, o);
      const double quench = std::exp(-sim.time_step() / 0.1);
      while (sim.time() < 30.0) {
        sim.step();
        sim.damp_velocities(quench);
      }
      rep.steps += sim.step_count();
      const dem::Diagnostics d = sim.quick_diagnostics();
      std::fprintf(stderr, "#   quench: max speed %.2e m/s, coordination %.2f, max overlap %.2e\n", max_speed(sim.particles()),
                   2.0 * static_cast<double>(d.contact_count) / static_cast<double>(count), d.max_overlap_fraction);
      pile = sim.particles();
    }
    dem::RelaxReport rr;
    pile = dem::relax_under_contact_law(std::move(pile), frictionless, o, 100.0, &rr);
    rep.steps += rr.steps;
    std::fprintf(stderr, "#   relax: %llu steps, coordination %.2f, K/|U| %.1e\n", static_cast<unsigned long long>(rr.steps),
                 2.0 * static_cast<double>(rr.contacts_after) / static_cast<double>(count), rr.kinetic_to_potential);
    double c[3], zero[3] = {0, 0, 0};
    pile.centre_of_mass(c);
    pile.shift(c, zero);
    out.released = std::move(pile);
    write_cache(path, out);
    rep.prepare_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  double volume = 0.0;
  for (double r : out.released.radius) volume += 4.0 / 3.0 * constants::pi * r * r * r;
  const double Rs = dem::second_moment_radius(out.released);
  rep.packing = volume / (4.0 / 3.0 * constants::pi * Rs * Rs * Rs);
  rep.coordination = coordination(out.released, threads);
  rep.confined_coordination = coordination(out.confined, threads);
  if (report) *report = rep;
  return out;
}

}  // namespace tidalfrag::bench
