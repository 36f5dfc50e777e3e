// DEM throughput and accuracy benchmark (issue 4 "Speed"). Prints its figures.
//   bench_dem [N ...]        default N = 2000 20000 (100000 with --large)
// For each N: a dense pile (cubic lattice of touching spheres, see lattice_pile), all four contact components, self-gravity (tree, theta 0.5) every
// step and every k = 20 steps; particle-steps/s, time per phase, memory per particle.
// Then, at N = 2000: force and energy error of k = 1, 5, 20, 100 and theta.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "dem/gravity/gravity.hpp"
#include "dem/simulation.hpp"

using namespace tidalfrag::dem;

namespace {

long resident_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

// Cubic lattice of touching spheres (radii within 2% of each other, 0.3-2.3% overlap)
// in a 100 m ball, density 3300 kg/m^3: a dense pile with ~3 contacts per sphere,
// built instantly (the settled power-law pile takes minutes to build).
ParticleArrays lattice_pile(std::size_t n, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double R = 100.0;
  const double spacing = R * std::cbrt(4.0 / 3.0 * M_PI / static_cast<double>(n));
  ParticleArrays p;
  const int m = static_cast<int>(std::ceil(R / spacing));
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k) {
        const double x = i * spacing, y = j * spacing, z = k * spacing;
        if (x * x + y * y + z * z > R * R || p.size() >= n) continue;
        // Touching lattice neighbours (6 contacts each, 0.3% overlap); a 5% size jitter.
        const double r = 0.5 * spacing * (1.003 + 0.02 * u(gen));
        p.add_sphere(x, y, z, r, 3300.0 * 4.0 / 3.0 * M_PI * r * r * r);
      }
  return p;
}

struct Run {
  double rate, per_step_ms;
  PhaseTimings t;
  std::size_t contacts, pairs;
  long kib;
};

Run run(std::size_t n, int k, int steps, int threads) {
  MaterialParameters mat;
  mat.expected_max_speed = 0.2;
  SimulationOptions o;
  o.effects = engine_effect_names();
  o.gravity = "tree";
  o.gravity_interval = k;
  o.threads = threads;
  const long before = resident_kib();
  Simulation sim(lattice_pile(n, 1), mat, o);
  for (int s = 0; s < 2 * k; ++s) sim.step();  // warm up (first neighbour list, gravity)
  const PhaseTimings t0 = sim.quick_diagnostics().timings;
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) sim.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Diagnostics d = sim.quick_diagnostics();
  Run r;
  r.rate = static_cast<double>(sim.particles().size()) * steps / wall;
  r.per_step_ms = 1e3 * wall / steps;
  r.t.neighbours = d.timings.neighbours - t0.neighbours;
  r.t.contacts = d.timings.contacts - t0.contacts;
  r.t.gravity = d.timings.gravity - t0.gravity;
  r.t.external = d.timings.external - t0.external;
  r.t.integration = d.timings.integration - t0.integration;
  r.contacts = d.contact_count;
  r.pairs = d.neighbour_pairs;
  r.kib = resident_kib() - before;
  return r;
}

void accuracy(int threads) {
  const std::size_t n = 2000;
  std::printf("\n# accuracy at N=%zu (all components, tree theta 0.5), 400 steps vs k=1\n", n);
  MaterialParameters mat;
  mat.expected_max_speed = 0.2;
  ParticleArrays pile = lattice_pile(n, 2);
  // Give it a spin so the state evolves.
  for (std::size_t i = 0; i < pile.size(); ++i) {
    pile.vx[i] = -1e-3 * pile.y[i];
    pile.vy[i] = 1e-3 * pile.x[i];
  }
  auto make = [&](int k, double theta, const std::string& g) {
    SimulationOptions o;
    o.effects = engine_effect_names();
    o.gravity = g;
    o.opening_angle = theta;
    o.gravity_interval = k;
    o.threads = threads;
    return Simulation(pile, mat, o);
  };
  Simulation ref = make(1, 0.5, "tree");
  const double e0 = ref.diagnostics().total_energy();
  for (int s = 0; s < 400; ++s) ref.step();
  const double e_ref = ref.diagnostics().total_energy();
  std::printf("k=1: energy change %.3e (relative to |E0|)\n", (e_ref - e0) / std::fabs(e0));
  for (int k : {5, 20, 100}) {
    Simulation s = make(k, 0.5, "tree");
    for (int q = 0; q < 400; ++q) s.step();
    double dv = 0.0, vref = 0.0;
    for (std::size_t i = 0; i < s.particles().size(); ++i) {
      dv += std::pow(s.particles().vx[i] - ref.particles().vx[i], 2) + std::pow(s.particles().vy[i] - ref.particles().vy[i], 2);
      vref += std::pow(ref.particles().vx[i], 2) + std::pow(ref.particles().vy[i], 2);
    }
    std::printf("k=%3d: energy vs k=1 %.3e, RMS velocity difference %.3e (relative)\n", k,
                (s.diagnostics().total_energy() - e_ref) / std::fabs(e0), std::sqrt(dv / vref));
  }
  // Force error of the tree against the direct sum.
  GravitySources src{pile.size(), pile.x.data(), pile.y.data(), pile.z.data(), pile.mass.data(), pile.radius.data()};
  std::vector<double> dx(n), dy(n), dz(n), tx(n), ty(n), tz(n);
  make_direct_gravity()->accelerations(src, dx.data(), dy.data(), dz.data());
  for (double theta : {1.0, 0.7, 0.5, 0.3}) {
    GravityOptions g;
    g.opening_angle = theta;
    make_tree_gravity(g)->accelerations(src, tx.data(), ty.data(), tz.data());
    double e2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = std::sqrt(dx[i] * dx[i] + dy[i] * dy[i] + dz[i] * dz[i]);
      e2 += (std::pow(tx[i] - dx[i], 2) + std::pow(ty[i] - dy[i], 2) + std::pow(tz[i] - dz[i], 2)) / (a * a);
    }
    std::printf("theta %.1f: RMS relative force error %.3e\n", theta, std::sqrt(e2 / n));
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  bool large = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--large")) large = true;
    else sizes.push_back(std::stoul(argv[a]));
  }
  if (sizes.empty()) sizes = {2000, 20000};
  if (large) sizes.push_back(100000);
  const int threads = omp_get_max_threads();
  std::printf("# DEM throughput, %d threads, all four contact components, tree gravity theta 0.5\n", threads);
  std::printf("%8s %4s %14s %10s | %8s %8s %8s %8s | %8s %8s %10s\n", "N", "k", "particle-st/s", "ms/step",
              "neigh%", "contact%", "gravity%", "integr%", "contacts", "pairs", "B/particle");
  std::vector<double> logn, logt;
  for (std::size_t n : sizes) {
    for (int k : {1, 20}) {
      const int steps = n >= 100000 ? 40 : (n >= 20000 ? 200 : 1000);
      const Run r = run(n, k, steps, threads);
      const double tot = r.t.total();
      std::printf("%8zu %4d %14.3e %10.3f | %8.1f %8.1f %8.1f %8.1f | %8zu %8zu %10.0f\n", n, k, r.rate,
                  r.per_step_ms, 100 * r.t.neighbours / tot, 100 * r.t.contacts / tot, 100 * r.t.gravity / tot,
                  100 * r.t.integration / tot, r.contacts, r.pairs, 1024.0 * r.kib / static_cast<double>(n));
      if (k == 20) {
        logn.push_back(std::log(static_cast<double>(n)));
        logt.push_back(std::log(r.per_step_ms));
      }
    }
  }
  if (logn.size() >= 2) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < logn.size(); ++i) { mx += logn[i]; my += logt[i]; }
    mx /= logn.size(); my /= logn.size();
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < logn.size(); ++i) { sxy += (logn[i] - mx) * (logt[i] - my); sxx += (logn[i] - mx) * (logn[i] - mx); }
    std::printf("cost per step ~ N^%.2f (k = 20)\n", sxy / sxx);
  }
  accuracy(threads);
  return 0;
}
