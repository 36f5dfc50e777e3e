// Slow conservation checks (label slow): the 1e5-step energy test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_support.hpp"

using namespace tidalfrag::dem;
using namespace tidalfrag::dem::testing;

// The check, 1e5 steps: labelled slow (about 30 s on the loaded CI box).
TEST(ConservationSlow, ElasticFrictionlessCloudConservesEnergyDirectSum1e5Steps) {
  expect_elastic_cloud_conserves_energy(100000);
}

