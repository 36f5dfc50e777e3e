// The paper-size parent body (label slow): 20,000 spheres, R_p 100 m, rho_p 2000 kg/m^3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/aggregate/aggregate_builder.hpp"

using namespace tidalfrag::dem;

TEST(AggregateSlow, TwentyThousandSpherePileMatchesSpec) {
  AggregateSpec spec;
  spec.count = 20000;
  spec.seed = 1;
  SimulationOptions o;
  o.threads = 2;
  o.gravity_interval = 5;
  const AggregateResult r = build_aggregate(spec, MaterialParameters{}, o);
  const ParticleArrays& p = r.particles;
  const double R = second_moment_radius(p);
  const double bulk = p.total_mass() / (4.0 / 3.0 * M_PI * R * R * R);
  std::printf("aggregate N=20000: R=%.3f m, bulk %.2f kg/m^3, particle density %.1f, max overlap %.4f%%, "
              "K/|U| %.2e, settled %d after %.0f s (%llu steps)\n",
              R, bulk, r.particle_density, 100 * r.max_overlap_fraction, r.kinetic_to_potential, r.settled,
              r.settle_time, static_cast<unsigned long long>(r.steps));
  EXPECT_TRUE(r.settled);
  EXPECT_NEAR(bulk / 2000.0, 1.0, 0.02);
  EXPECT_NEAR(R / 100.0, 1.0, 0.02);
  EXPECT_LT(r.max_overlap_fraction, 0.01);
  EXPECT_LT(r.kinetic_to_potential, 1e-8);
}
