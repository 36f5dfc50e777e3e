// Direct summation: the reference solver.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/constants.hpp"
#include "dem/engine/gravity/gravity.hpp"
#include "dem/engine/gravity/uniform_sphere_cloud.hpp"
#include "gravity_test_support.hpp"

namespace tidalfrag::dem {
namespace {

using testing::Field;
using testing::accelerations;

SphereCloud two_spheres(double separation, double r1, double r2) {
  SphereCloud c;
  c.x = {0.0, separation};
  c.y = {0.0, 0.0};
  c.z = {0.0, 0.0};
  c.mass = {3.0e6, 5.0e5};
  c.radius = {r1, r2};
  return c;
}

TEST(DirectGravity, TwoSeparatedSpheresFeelExactInverseSquare) {
  auto solver = make_direct_gravity();
  const double d = 7.5;
  const SphereCloud c = two_spheres(d, 2.0, 1.5);
  const Field a = accelerations(*solver, c);
  const double G = constants::G;
  EXPECT_NEAR(a.x[0], G * c.mass[1] / (d * d), 1e-14 * G * c.mass[1] / (d * d));
  EXPECT_NEAR(a.x[1], -G * c.mass[0] / (d * d), 1e-14 * G * c.mass[0] / (d * d));
  EXPECT_EQ(a.y[0], 0.0);
  EXPECT_EQ(a.z[1], 0.0);
  EXPECT_NEAR(solver->potential_energy(c.sources()), -G * c.mass[0] * c.mass[1] / d,
              1e-14 * G * c.mass[0] * c.mass[1] / d);
}

TEST(DirectGravity, OverlappingSpheresUseTheBoundedKernel) {
  auto solver = make_direct_gravity();
  const double s = 3.5, d = 0.5 * s;  // centres at half the contact distance
  const Field a = accelerations(*solver, two_spheres(d, 2.0, 1.5));
  const double u = d / s;
  const double expected = constants::G * 5.0e5 * u * (2.5 - 1.5 * u * u) / (s * s);
  EXPECT_NEAR(a.x[0], expected, 1e-14 * expected);
  EXPECT_LT(a.x[0], constants::G * 5.0e5 / (d * d));  // weaker than the 1/r^2 it replaces
}

TEST(DirectGravity, NewtonsThirdLawConservesMomentum) {
  SphereCloudSpec spec;
  spec.count = 2000;
  const SphereCloud c = make_uniform_sphere_cloud(spec);
  auto solver = make_direct_gravity();
  const Field a = accelerations(*solver, c);
  double px = 0, py = 0, pz = 0, scale = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    px += c.mass[i] * a.x[i];
    py += c.mass[i] * a.y[i];
    pz += c.mass[i] * a.z[i];
    scale += c.mass[i] * std::sqrt(a.x[i] * a.x[i] + a.y[i] * a.y[i] + a.z[i] * a.z[i]);
  }
  EXPECT_LT(std::sqrt(px * px + py * py + pz * pz), 1e-13 * scale);
}

TEST(DirectGravity, PotentialEnergyGradientIsTheForce) {
  SphereCloudSpec spec;
  spec.count = 300;
  spec.body_radius = 10.0;  // dense: many overlapping (softened) pairs
  SphereCloud c = make_uniform_sphere_cloud(spec);
  auto solver = make_direct_gravity();
  const Field a = accelerations(*solver, c);
  for (std::size_t k : {std::size_t{0}, std::size_t{17}, std::size_t{211}}) {
    const double h = 1e-4 * c.radius[k];
    const double x0 = c.x[k];
    c.x[k] = x0 + h;
    const double up = solver->potential_energy(c.sources());
    c.x[k] = x0 - h;
    const double down = solver->potential_energy(c.sources());
    c.x[k] = x0;
    const double force = -(up - down) / (2 * h);
    EXPECT_NEAR(force, c.mass[k] * a.x[k], 1e-6 * c.mass[k] * std::abs(a.x[k]) + 1e-9)
        << "particle " << k;
  }
}

TEST(DirectGravity, UniformSphereBindingEnergy) {
  // Each centre is uniform in a ball of radius R - r_i. For uniform balls of radii
  // a <= b about one centre the mean inverse distance is (3 b^2 - 3 a^2/5) / (2 b^3)
  // (the interior potential of the larger ball averaged over the smaller), so
  // E[U] = -G sum_{i<j} m_i m_j <1/r_ij>; for equal radii this is -(3/5) G M^2/R.
  SphereCloudSpec spec;
  spec.count = 2000;
  const SphereCloud c = make_uniform_sphere_cloud(spec);
  double mass = 0;
  for (double m : c.mass) mass += m;
  EXPECT_NEAR(mass, spec.bulk_density * 4.0 / 3.0 * constants::pi * std::pow(spec.body_radius, 3),
              1e-9 * mass);
  double expected = 0.0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    for (std::size_t j = i + 1; j < c.x.size(); ++j) {
      const double a = std::min(spec.body_radius - c.radius[i], spec.body_radius - c.radius[j]);
      const double b = std::max(spec.body_radius - c.radius[i], spec.body_radius - c.radius[j]);
      expected -= constants::G * c.mass[i] * c.mass[j] * (3 * b * b - 0.6 * a * a) / (2 * b * b * b);
    }
  }
  const double u = make_direct_gravity()->potential_energy(c.sources());
  // Sampling scatter of U for N = 2000 random centres is about 1%.
  EXPECT_NEAR(u / expected, 1.0, 0.03) << "U / (-(3/5) G M^2/R) = "
                                       << u / (-0.6 * constants::G * mass * mass / spec.body_radius);
}

TEST(DirectGravity, BitwiseDeterministicAcrossRunsAndThreadCounts) {
  SphereCloudSpec spec;
  spec.count = 1500;
  const SphereCloud c = make_uniform_sphere_cloud(spec);
  GravityOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Field a1 = accelerations(*make_direct_gravity(two), c);
  const Field a2 = accelerations(*make_direct_gravity(two), c);
  const Field a3 = accelerations(*make_direct_gravity(one), c);
  EXPECT_EQ(a1.x, a2.x);
  EXPECT_EQ(a1.y, a2.y);
  EXPECT_EQ(a1.z, a3.z);
  EXPECT_EQ(make_direct_gravity(two)->potential_energy(c.sources()),
            make_direct_gravity(one)->potential_energy(c.sources()));
}

TEST(DirectGravity, SourceIdsMakeTheResultIndependentOfTheSourceOrder) {
  SphereCloudSpec spec;
  spec.count = 600;
  spec.body_radius = 30.0;
  EXPECT_EQ(testing::differences_under_shuffle(*make_direct_gravity(), make_uniform_sphere_cloud(spec), 600), 0u);
}

TEST(DirectGravity, RejectsNonPositiveRadiusAndUnknownSolver) {
  SphereCloud c = two_spheres(5.0, 1.0, 1.0);
  c.radius[1] = 0.0;
  std::vector<double> ax(2), ay(2), az(2);
  EXPECT_THROW(make_direct_gravity()->accelerations(c.sources(), ax.data(), ay.data(), az.data()),
               std::invalid_argument);
  EXPECT_THROW(make_gravity("fmm"), std::invalid_argument);
  EXPECT_EQ(make_gravity("direct")->name(), "direct");
  for (const GravityMethod method : {GravityMethod::tree, GravityMethod::direct})
    EXPECT_EQ(make_gravity(method)->name(), choice_name(method));
}

}  // namespace
}  // namespace tidalfrag::dem
