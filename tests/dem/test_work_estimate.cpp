// The engine's cost model for the stages' work estimates (dem/engine/work_estimate.hpp): the
// measured per-particle costs, composed by gravity solver and refresh interval.
#include <gtest/gtest.h>

#include "dem/engine/work_estimate.hpp"

namespace {

using namespace tidalfrag::dem;

SimulationOptions with_gravity(const std::string& solver, int interval, double theta = 0.5) {
  SimulationOptions o;
  o.gravity = solver;
  o.gravity_interval = interval;
  o.opening_angle = theta;
  return o;
}

TEST(WorkEstimate, ComposesContactsAndGravityPerStep) {
  // Contacts alone: the measured 2.6e-7 core-s per particle-step.
  const StepCost none = engine_step_cost(with_gravity("none", 1), 20000);
  EXPECT_DOUBLE_EQ(none.gravity_per_step, 0.0);
  EXPECT_DOUBLE_EQ(none.total(), 2.6e-7);
  // A tree evaluation (2.3e-6 per particle at theta 0.5) every 50 steps.
  const StepCost tree50 = engine_step_cost(with_gravity("tree", 50), 20000);
  EXPECT_DOUBLE_EQ(tree50.gravity_per_step, 2.3e-6 / 50);
  EXPECT_NE(tree50.detail.find("every 50 steps"), std::string::npos) << tree50.detail;
  // Every step costs 50 times the gravity; a smaller opening angle costs more.
  EXPECT_DOUBLE_EQ(engine_step_cost(with_gravity("tree", 1), 20000).gravity_per_step, 2.3e-6);
  EXPECT_GT(engine_step_cost(with_gravity("tree", 50, 0.3), 20000).gravity_per_step, tree50.gravity_per_step);
  // The direct sum grows with N (4e-9 core-s per pair): at N = 20,000 every step it is
  // 8e-5 core-s per particle, 35 times a tree evaluation.
  EXPECT_DOUBLE_EQ(engine_step_cost(with_gravity("direct", 1), 20000).gravity_per_step, 8e-5);
  EXPECT_DOUBLE_EQ(engine_step_cost(with_gravity("direct", 1), 2000).gravity_per_step, 8e-6);
}

}  // namespace
