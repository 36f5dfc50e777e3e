// Slow conservation checks (label slow): the 1e5-step energy test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_support.hpp"

using namespace tidalfrag::dem;
using namespace tidalfrag::dem::testing;

// The check, 1e5 steps: labelled slow (about 30 s on the loaded CI box).
TEST(ConservationSlow, ElasticFrictionlessCloudConservesEnergyDirectSum1e5Steps) {
  Simulation sim = collapsing_cloud({DemEffect::self_gravity}, 1.0, "direct", 0.5);
  const double drift = energy_drift(sim, 100000);
  std::printf("energy drift (direct, eps=1, 1e5 steps, N=200): %.3e; contacts at end %zu\n", drift,
              sim.quick_diagnostics().contact_count);
  EXPECT_GT(sim.quick_diagnostics().neighbour_rebuilds, 1u);
  EXPECT_LT(drift, 1e-4);
}

