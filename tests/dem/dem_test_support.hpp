#pragma once
// Small scenes shared by the DEM engine tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>

#include "dem/engine/simulation.hpp"

namespace tidalfrag::dem::testing {

// Per-particle acceleration given by a callback (uniform pulls, a bed's gravity). The
// callback sees the particles and accelerations in the caller's order (particle k is
// the k-th given to the Simulation), whatever order the engine keeps its slots in.
class LambdaField : public ExternalField {
 public:
  using Fn = std::function<void(double t, const ParticleArrays&, double*, double*, double*)>;
  explicit LambdaField(Fn f) : f_(std::move(f)) {}
  void add_accelerations(double t, const ParticleArrays& p, const std::uint32_t* ids, double* ax, double* ay,
                         double* az) const override {
    const std::size_t n = p.size();
    ParticleArrays q = p;
    std::vector<double> bx(n, 0.0), by(n, 0.0), bz(n, 0.0);
    const std::pair<const std::vector<double>*, std::vector<double>*> arrays[] = {
        {&p.x, &q.x}, {&p.y, &q.y}, {&p.z, &q.z}, {&p.vx, &q.vx}, {&p.vy, &q.vy},
        {&p.vz, &q.vz}, {&p.radius, &q.radius}, {&p.mass, &q.mass}};
    for (const auto& [from, to] : arrays)
      for (std::size_t k = 0; k < n; ++k) (*to)[ids[k]] = (*from)[k];
    f_(t, q, bx.data(), by.data(), bz.data());
    for (std::size_t k = 0; k < n; ++k) {
      ax[k] += bx[ids[k]];
      ay[k] += by[ids[k]];
      az[k] += bz[ids[k]];
    }
  }

 private:
  Fn f_;
};

inline double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * M_PI * r * r * r; }

// A random, non-overlapping cloud of n spheres (radii in [r, 1.5 r]) inside radius R.
inline ParticleArrays random_cloud(std::size_t n, double R, double r, double rho, unsigned seed,
                                   double speed = 0.0, double spin = 0.0) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleArrays p;
  while (p.size() < n) {
    const double c[3] = {u(gen) * R, u(gen) * R, u(gen) * R};
    if (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] > R * R) continue;
    const double ri = r * (1.25 + 0.25 * u(gen));
    bool free = true;
    for (std::size_t j = 0; j < p.size() && free; ++j) {
      const double dx = p.x[j] - c[0], dy = p.y[j] - c[1], dz = p.z[j] - c[2];
      free = dx * dx + dy * dy + dz * dz > (ri + p.radius[j]) * (ri + p.radius[j]);
    }
    if (!free) continue;
    p.add_sphere(c[0], c[1], c[2], ri, sphere_mass(ri, rho));
    const std::size_t i = p.size() - 1;
    p.vx[i] = speed * u(gen);
    p.vy[i] = speed * u(gen);
    p.vz[i] = speed * u(gen);
    p.wx[i] = spin * u(gen);
    p.wy[i] = spin * u(gen);
    p.wz[i] = spin * u(gen);
  }
  return p;
}

inline SimulationOptions contact_only(DemEffects effects) {
  SimulationOptions o;
  o.effects = std::move(effects);
  o.gravity = "none";
  o.threads = 1;
  return o;
}


// 200 spheres (r 0.5 .. 0.75 m, 2000 kg/m^3) at rest in a 5 m ball: they collapse,
// collide and rebound for ~2.6 free-fall times within 1e5 steps.
inline Simulation collapsing_cloud(DemEffects effects, double eps, const std::string& gravity,
                            double theta, std::size_t n = 200, double speed = 0.0, double spin = 0.0) {
  MaterialParameters m;
  m.eps_N = m.eps_S = eps;
  m.expected_max_speed = 5e-3;
  SimulationOptions o;
  o.effects = std::move(effects);
  o.gravity = gravity;
  o.opening_angle = theta;
  o.threads = 1;
  o.steps_per_contact = 30.0;  // dt = contact time / 30 (about 0.057 s here)
  return Simulation(random_cloud(n, 5.0, 0.5, 2000.0, 7, speed, spin), m, o);
}

inline double energy_drift(Simulation& sim, std::uint64_t steps) {
  const double e0 = sim.diagnostics().total_energy();
  double worst = 0.0;
  for (std::uint64_t s = 0; s < steps; ++s) {
    sim.step();
    if (sim.step_count() % 5000 == 0) worst = std::max(worst, std::fabs(sim.diagnostics().total_energy() - e0));
  }
  return worst / std::fabs(e0);
}

// The integrator's energy check: the elastic, frictionless N = 200 cloud collapsing under
// direct-sum self-gravity (softening 1) keeps its total energy to 1e-4 of |E0| over
// `steps` steps while the neighbour list is rebuilt (docs/model.md sections 3-7).
inline void expect_elastic_cloud_conserves_energy(std::uint64_t steps) {
  Simulation sim = collapsing_cloud({DemEffect::self_gravity}, 1.0, "direct", 0.5);
  const double drift = energy_drift(sim, steps);
  std::printf("energy drift (direct, eps=1, %llu steps, N=200): %.3e; contacts at end %zu\n",
              static_cast<unsigned long long>(steps), drift, sim.quick_diagnostics().contact_count);
  EXPECT_GT(sim.quick_diagnostics().neighbour_rebuilds, 1u);
  EXPECT_LT(drift, 1e-4);
}


}  // namespace tidalfrag::dem::testing
