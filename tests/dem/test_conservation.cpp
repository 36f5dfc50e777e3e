// Conservation laws of the integrator with self-gravity (docs/model.md sections 3-7).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_support.hpp"

using namespace tidalfrag::dem;
using namespace tidalfrag::dem::testing;


TEST(Conservation, ElasticFrictionlessCloudConservesEnergyDirectSum) {
  expect_elastic_cloud_conserves_energy(20000);
}

TEST(Conservation, AllComponentsConserveAngularMomentum) {
  Simulation sim = collapsing_cloud(engine_effects(), 0.55, "direct", 0.5, 200, 1e-3, 1e-3);
  sim.set_cohesion(5.0);
  const Diagnostics d0 = sim.diagnostics();
  const double L0 = std::hypot(d0.angular_momentum[0], d0.angular_momentum[1], d0.angular_momentum[2]);
  sim.advance_to(800.0);
  const Diagnostics d1 = sim.diagnostics();
  double diff = 0.0;
  for (int a = 0; a < 3; ++a) diff = std::max(diff, std::fabs(d1.angular_momentum[a] - d0.angular_momentum[a]));
  std::printf("angular momentum: |L| %.6e, max component change %.3e (relative %.3e), contacts %zu\n", L0,
              diff, diff / L0, d1.contact_count);
  EXPECT_GT(d1.contact_count, 50u) << "the test must exercise contacts";
  EXPECT_LT(d1.total_energy(), d0.total_energy()) << "eps 0.55 and friction dissipate";
  EXPECT_LT(diff / L0, 1e-10);
}

TEST(Conservation, TreeEnergyDriftFallsWithOpeningAngle) {
  double drift[3];
  const double theta[3] = {1.0, 0.5, 0.25};
  for (int k = 0; k < 3; ++k) {
    Simulation sim = collapsing_cloud({DemEffect::self_gravity}, 1.0, "tree", theta[k]);
    drift[k] = energy_drift(sim, 10000);
    std::printf("tree theta %.2f: energy drift over 1e4 steps %.3e\n", theta[k], drift[k]);
  }
  EXPECT_LT(drift[2], drift[0]);
  EXPECT_LT(drift[1], drift[0]);
}
