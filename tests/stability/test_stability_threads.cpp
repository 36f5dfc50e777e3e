// The DEM hot loop on two threads: a 2,000-sphere pile with every
// contact component, cohesion and Barnes-Hut gravity, spinning so that contacts open
// and close and the neighbour list is rebuilt. In the default run it checks that two
// threads give bit-for-bit the one-thread state (docs/architecture.md "Reproducible results";
// pair forces go to per-pair buffers gathered in a fixed order). scripts/tsan_dem.sh
// runs the same test under ThreadSanitizer (build-tsan/), where it must be race-free.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "dem/engine/simulation.hpp"

using namespace tidalfrag::dem;

namespace {

// Simple-cubic lattice of r = 0.5 m spheres 1e-4 of a radius into each other, the
// `count` sites nearest the centre, spinning rigidly about z at 0.1 rad/s: the rim
// (~0.8 m/s at N = 2,000) pulls harder than cohesion holds, so the outer layers peel
// off, contacts open, and particles cross the Verlet skin (neighbour rebuilds).
ParticleArrays spinning_pile(std::size_t count) {
  const double r = 0.5, spacing = 2 * r - 5e-5, rho = 2000.0;
  struct Site {
    double x, y, z, d2;
  };
  std::vector<Site> sites;
  const int h = static_cast<int>(std::ceil(0.5 * std::cbrt(6.0 * static_cast<double>(count) / M_PI))) + 1;
  for (int i = -h; i <= h; ++i)
    for (int j = -h; j <= h; ++j)
      for (int k = -h; k <= h; ++k) {
        const double x = i * spacing, y = j * spacing, z = k * spacing;
        sites.push_back({x, y, z, x * x + y * y + z * z});
      }
  std::stable_sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) { return a.d2 < b.d2; });
  ParticleArrays p;
  const double omega = 0.1;
  for (std::size_t n = 0; n < count; ++n) {
    const Site& s = sites[n];
    p.add_sphere(s.x, s.y, s.z, r, rho * 4.0 / 3.0 * M_PI * r * r * r);
    p.vx.back() = -omega * s.y;
    p.vy.back() = omega * s.x;
    p.wz.back() = omega;
  }
  return p;
}

// TIDALFRAG_PILE_STEPS and TIDALFRAG_PILE_COUNT let scripts/tsan_dem.sh choose the
// length under TSan, and docs/limits.md measure memory at larger N.
int env_or(const char* name, int fallback) {
  const char* s = std::getenv(name);
  return s ? std::max(1, std::atoi(s)) : fallback;
}
std::size_t pile_count() { return static_cast<std::size_t>(env_or("TIDALFRAG_PILE_COUNT", 2000)); }
int steps() { return env_or("TIDALFRAG_PILE_STEPS", 300); }

Simulation pile(int threads) {
  MaterialParameters m;
  m.cohesion = 400.0;            // the paper's C5.2 preset
  m.expected_max_speed = 0.5;    // k_N: 1% overlap at 0.5 m/s (the spin sets speeds, not gravity)
  SimulationOptions o;
  o.effects = engine_effects();
  o.gravity = "tree";
  o.threads = threads;
  return Simulation(spinning_pile(pile_count()), m, o);
}

}  // namespace

TEST(StabilityThreads, TwoThousandSpherePileIsIdenticalOnOneAndTwoThreads) {
  Simulation one = pile(1), two = pile(2);
  const std::size_t initial_contacts = one.quick_diagnostics().contact_count;
  const int n = steps();
  for (int s = 0; s < n; ++s) {
    one.step();
    two.step();
  }
  const Diagnostics d = two.diagnostics();
  std::printf("pile: %d steps, %zu -> %zu contacts, %llu neighbour rebuilds, max overlap %.3e\n", n,
              initial_contacts, d.contact_count, static_cast<unsigned long long>(d.neighbour_rebuilds), d.max_overlap_fraction);
  EXPECT_GT(initial_contacts, 2 * pile_count()) << "the pile must start in contact";
  EXPECT_LT(d.contact_count, initial_contacts) << "contacts must open";
  EXPECT_GT(d.contact_count, pile_count() / 4) << "and enough remain to keep the loop busy";
  EXPECT_GE(d.neighbour_rebuilds, 2u) << "particles must cross the skin";
  EXPECT_TRUE(std::isfinite(d.total_energy()));
  EXPECT_LT(d.max_overlap_fraction, 0.03);
  const auto &p = one.particles(), &q = two.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.x[i], q.x[i]) << i;
    ASSERT_EQ(p.vy[i], q.vy[i]) << i;
    ASSERT_EQ(p.wz[i], q.wz[i]) << i;
  }
}
