// Barnes-Hut tree against the direct sum.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/constants.hpp"
#include "dem/engine/gravity/force_error.hpp"
#include "dem/engine/gravity/gravity.hpp"
#include "dem/engine/gravity/uniform_sphere_cloud.hpp"
#include "gravity_test_support.hpp"

namespace tidalfrag::dem {
namespace {

using testing::Field;
using testing::accelerations;

ForceError error_against(const Field& a, const Field& ref) {
  return relative_force_error(a.x, a.y, a.z, ref.x, ref.y, ref.z);
}

GravityOptions tree_options(double theta, bool quadrupole = true) {
  GravityOptions o;
  o.opening_angle = theta;
  o.quadrupole = quadrupole;
  return o;
}

// The brief's accuracy case: 10,000 spheres uniform in a 100 m ball, dN/dr ~ r^-3
// with r_max/r_min = 3.
const SphereCloud& packed_sphere() {
  static const SphereCloud cloud = [] {
    SphereCloudSpec spec;
    spec.count = 10000;
    spec.body_radius = 100.0;
    spec.radius_ratio = 3.0;
    return make_uniform_sphere_cloud(spec);
  }();
  return cloud;
}

const Field& packed_sphere_direct() {
  static const Field field = accelerations(*make_direct_gravity(), packed_sphere());
  return field;
}

TEST(TreeGravity, RmsForceErrorBelow1e3AtTheta05) {
  const ForceError e = error_against(accelerations(*make_tree_gravity(tree_options(0.5)), packed_sphere()),
                                     packed_sphere_direct());
  EXPECT_EQ(e.count, packed_sphere().x.size());
  EXPECT_LT(e.rms, 1e-3) << "max relative error " << e.max;
}

TEST(TreeGravity, ErrorFallsAsThetaFalls) {
  double previous = 1.0;
  for (double theta : {1.0, 0.7, 0.5, 0.3, 0.15}) {
    const double rms = error_against(accelerations(*make_tree_gravity(tree_options(theta)), packed_sphere()),
                                     packed_sphere_direct()).rms;
    EXPECT_LT(rms, previous) << "theta " << theta;
    previous = rms;
  }
  EXPECT_LT(previous, 1e-5);  // converges to the (softened) direct sum
}

TEST(TreeGravity, QuadrupoleBeatsMonopole) {
  for (double theta : {0.7, 0.5}) {
    const double mono = error_against(accelerations(*make_tree_gravity(tree_options(theta, false)), packed_sphere()),
                                      packed_sphere_direct()).rms;
    const double quad = error_against(accelerations(*make_tree_gravity(tree_options(theta, true)), packed_sphere()),
                                      packed_sphere_direct()).rms;
    EXPECT_LT(quad, 0.5 * mono) << "theta " << theta;
  }
}

TEST(TreeGravity, PotentialEnergyMatchesDirect) {
  SphereCloudSpec spec;
  spec.count = 4000;
  const SphereCloud c = make_uniform_sphere_cloud(spec);
  const double direct = make_direct_gravity()->potential_energy(c.sources());
  const double tree = make_tree_gravity(tree_options(0.5))->potential_energy(c.sources());
  EXPECT_NEAR(tree, direct, 1e-4 * std::abs(direct));
}

TEST(TreeGravity, TwoSeparatedSpheresFeelExactInverseSquare) {
  SphereCloud c;
  c.x = {-1.0, 4.0};
  c.y = {0.5, 0.5};
  c.z = {2.0, 2.0};
  c.mass = {1.0e6, 2.0e6};
  c.radius = {1.0, 2.0};
  const Field a = accelerations(*make_tree_gravity(), c);
  const double expected = constants::G * 2.0e6 / 25.0;
  EXPECT_NEAR(a.x[0], expected, 1e-14 * expected);
  EXPECT_NEAR(a.x[1], -0.5 * expected, 1e-14 * expected);
}

TEST(TreeGravity, TouchingNeighboursMatchDirectSoftenedKernel) {
  // A tight pile where most pairs overlap: every softened pair must come from the
  // leaves, never from a multipole, so the tree reproduces the direct sum closely.
  SphereCloudSpec spec;
  spec.count = 3000;
  spec.body_radius = 10.0;
  spec.packing_fraction = 0.9;
  const SphereCloud c = make_uniform_sphere_cloud(spec);
  const ForceError e = error_against(accelerations(*make_tree_gravity(tree_options(0.5)), c),
                                     accelerations(*make_direct_gravity(), c));
  EXPECT_LT(e.rms, 1e-3);
}

TEST(TreeGravity, DegenerateInputs) {
  auto tree = make_tree_gravity();
  EXPECT_NO_THROW(tree->accelerations(GravitySources{}, nullptr, nullptr, nullptr));
  EXPECT_EQ(tree->potential_energy(GravitySources{}), 0.0);
  // 40 coincident spheres: one key for all, so the tree stops at its depth limit;
  // the softened kernel gives zero force at zero separation.
  SphereCloud c;
  c.x.assign(40, 3.0); c.y.assign(40, -2.0); c.z.assign(40, 1.0);
  c.mass.assign(40, 1.0e3); c.radius.assign(40, 0.5);
  c.x.push_back(50.0); c.y.push_back(-2.0); c.z.push_back(1.0);
  c.mass.push_back(1.0e3); c.radius.push_back(0.5);
  const Field a = accelerations(*tree, c);
  const double pull = constants::G * 1.0e3 / (47.0 * 47.0);
  EXPECT_NEAR(a.x[0], pull, 1e-12 * pull);
  EXPECT_NEAR(a.x[40], -40.0 * pull, 1e-12 * 40.0 * pull);
}

TEST(TreeGravity, BitwiseDeterministicAcrossRunsAndThreadCounts) {
  GravityOptions two = tree_options(0.5), one = tree_options(0.5);
  two.threads = 2;
  one.threads = 1;
  auto solver = make_tree_gravity(two);
  const Field a1 = accelerations(*solver, packed_sphere());
  const Field a2 = accelerations(*solver, packed_sphere());
  const Field a3 = accelerations(*make_tree_gravity(one), packed_sphere());
  EXPECT_EQ(a1.x, a2.x);
  EXPECT_EQ(a1.y, a2.y);
  EXPECT_EQ(a1.z, a2.z);
  EXPECT_EQ(a1.x, a3.x);
  EXPECT_EQ(solver->potential_energy(packed_sphere().sources()),
            make_tree_gravity(one)->potential_energy(packed_sphere().sources()));
}

TEST(TreeGravity, SourceIdsMakeTheResultIndependentOfTheSourceOrder) {
  // The DEM engine hands its particles over in its own (re-sorted) slot order; with
  // ids the tree breaks Morton-key ties by id, so nothing depends on that order.
  EXPECT_EQ(testing::differences_under_shuffle(*make_tree_gravity(tree_options(0.5)), packed_sphere(), 3000), 0u);
}

TEST(TreeGravity, RejectsBadOptions) {
  EXPECT_THROW(make_tree_gravity(tree_options(0.0)), std::invalid_argument);
  EXPECT_THROW(make_tree_gravity(tree_options(2.0)), std::invalid_argument);
  GravityOptions o;
  o.leaf_size = 0;
  EXPECT_THROW(make_tree_gravity(o), std::invalid_argument);
  EXPECT_EQ(make_gravity("tree")->name(), "tree");
}

}  // namespace
}  // namespace tidalfrag::dem
