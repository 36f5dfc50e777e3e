// Rigid-body analysis on bodies with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "core/rigid_body.hpp"

using namespace tidalfrag;

namespace {
std::vector<SphereSample> rod(int n, double r, const Eigen::Vector3d& spin_axis, double omega) {
  std::vector<SphereSample> s(n);
  for (int i = 0; i < n; ++i) {
    s[i].mass = 1.0;
    s[i].radius = r;
    s[i].position = Eigen::Vector3d((i - (n - 1) / 2.0) * 2 * r, 0.0, 0.0);
    Eigen::Vector3d w = omega * spin_axis;
    s[i].velocity = w.cross(s[i].position);
    s[i].spin = w;
  }
  return s;
}
}  // namespace

TEST(RigidBody, SingleSphere) {
  SphereSample s;
  s.mass = 10.0;
  s.radius = 2.0;
  auto p = analyse_rigid_body({s});
  EXPECT_NEAR(p.a, p.c, 1e-12);
  EXPECT_NEAR(p.c / p.a, 1.0, 1e-12);
  // 0.4 m r^2 for a sphere -> equivalent ellipsoid is the sphere itself.
  EXPECT_NEAR(p.a, 2.0, 1e-12);
  EXPECT_NEAR(p.bulk_density, 10.0 / (4.0 / 3.0 * constants::pi * 8.0), 1e-12);
  EXPECT_TRUE(std::isinf(p.effective_spin_period));
}

TEST(RigidBody, RodSpinningAboutShortAxisIsLambdaPlusOne) {
  const double omega = 1e-3;
  auto p = analyse_rigid_body(rod(10, 1.0, Eigen::Vector3d::UnitZ(), omega));
  EXPECT_NEAR(p.rotation_index, 1.0, 1e-9);
  EXPECT_NEAR(p.effective_spin_period, 2 * constants::pi / omega, 1e-6);
  EXPECT_NEAR(p.dynamic_inertia, p.principal_moments[2], 1e-9 * p.principal_moments[2]);
  EXPECT_LT(p.c / p.a, 0.3);
  EXPECT_GT(p.a, 5 * p.c);
}

TEST(RigidBody, RodSpinningAboutLongAxisIsLambdaMinusOne) {
  auto p = analyse_rigid_body(rod(10, 1.0, Eigen::Vector3d::UnitX(), 1e-3));
  EXPECT_NEAR(p.rotation_index, -1.0, 1e-9);
  EXPECT_NEAR(p.dynamic_inertia, p.principal_moments[0], 1e-9 * p.principal_moments[0]);
}

TEST(RigidBody, TriaxialIntermediateAxisIsZeroAndTumblingIsBetween) {
  // A 3 x 2 x 1 block of spheres: distinct moments.
  std::vector<SphereSample> s;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 2; ++k) {
        SphereSample x;
        x.mass = 1;
        x.radius = 0.5;
        x.position = Eigen::Vector3d(i, j, k);
        s.push_back(x);
      }
  auto spin = [&](const Eigen::Vector3d& w) {
    auto t = s;
    for (auto& x : t) {
      x.velocity = w.cross(x.position - Eigen::Vector3d(2.5, 1, 0.5));
      x.spin = w;
    }
    return analyse_rigid_body(t);
  };
  auto base = analyse_rigid_body(s);
  Eigen::Vector3d mid = base.principal_axes.col(1);
  EXPECT_NEAR(spin(1e-3 * mid).rotation_index, 0.0, 1e-9);
  double lam = spin(1e-3 * Eigen::Vector3d(0.3, 0.2, 1.0).normalized()).rotation_index;
  EXPECT_GT(lam, -1.0);
  EXPECT_LT(lam, 1.0);
  EXPECT_GT(base.a, base.b);
  EXPECT_GT(base.b, base.c);
}

TEST(RigidBody, RotationIndexBranches) {
  EXPECT_DOUBLE_EQ(rotation_index(3.0, 1.0, 2.0, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(rotation_index(2.5, 1.0, 2.0, 3.0), 0.5);
  EXPECT_DOUBLE_EQ(rotation_index(1.5, 1.0, 2.0, 3.0), -0.5);
  EXPECT_DOUBLE_EQ(rotation_index(1.0, 1.0, 2.0, 3.0), -1.0);
}
