// flyby.initial_spin: the scene key, the rigid rotation it sets, and a flyby that starts
// with the pile rigidly rotating at the requested angular velocity.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/constants.hpp"
#include "dem/flyby/initial_spin.hpp"
#include "flyby_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tidalfrag;
using namespace tidalfrag::dem;

struct RotationState {
  Eigen::Vector3d centre, velocity, angular_momentum;  // L about the centre of mass
  Eigen::Matrix3d inertia;                             // about the centre of mass, spheres' own included
};

RotationState rotation_state(const std::vector<double>& m, const std::vector<double>& r, const Matrix& x,
                             const Matrix& v, const Matrix& w) {
  RotationState s;
  double M = 0.0;
  s.centre.setZero();
  s.velocity.setZero();
  for (std::size_t i = 0; i < m.size(); ++i) {
    M += m[i];
    s.centre += m[i] * Eigen::Vector3d(x(i, 0), x(i, 1), x(i, 2));
    s.velocity += m[i] * Eigen::Vector3d(v(i, 0), v(i, 1), v(i, 2));
  }
  s.centre /= M;
  s.velocity /= M;
  s.inertia.setZero();
  s.angular_momentum.setZero();
  for (std::size_t i = 0; i < m.size(); ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(x(i, 0), x(i, 1), x(i, 2)) - s.centre;
    const Eigen::Vector3d u = Eigen::Vector3d(v(i, 0), v(i, 1), v(i, 2)) - s.velocity;
    const double own = 0.4 * m[i] * r[i] * r[i];
    s.inertia += m[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()) +
                 own * Eigen::Matrix3d::Identity();
    s.angular_momentum += m[i] * d.cross(u) + own * Eigen::Vector3d(w(i, 0), w(i, 1), w(i, 2));
  }
  return s;
}

Matrix as_matrix(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c) {
  return stack_columns(a, b, c);
}

std::optional<SpinVector> parse(const std::string& yaml) {
  auto root = ConfigNode::load_string("initial_spin: " + yaml + "\n", "spin.yaml");
  return read_initial_spin(root.child("initial_spin"));
}

}  // namespace

TEST(InitialSpin, SceneKeyPeriodAxisOrVector) {
  const double day = constants::day;
  auto s = parse("{period: 6 h, axis: [0, 0, 2]}");
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ((*s)[2], 2 * constants::pi / (0.25 * day));
  EXPECT_EQ((*s)[0], 0.0);
  s = parse("{period: 1 d, axis: [1, 0, -1]}");  // normalised; the sign is the sense
  EXPECT_NEAR((*s)[0], 2 * constants::pi / day / std::sqrt(2.0), 1e-18);
  EXPECT_NEAR((*s)[2], -2 * constants::pi / day / std::sqrt(2.0), 1e-18);
  s = parse("{vector: [1e-4 rad/s, 0 rad/s, -2e-4 rad/s]}");
  EXPECT_EQ(*s, (SpinVector{1e-4, 0.0, -2e-4}));
  auto absent = ConfigNode::load_string("other: 1\n", "none.yaml");
  EXPECT_FALSE(read_initial_spin(absent.child("initial_spin")));
  for (const char* bad : {"{period: 6 h}", "{axis: [0, 0, 1]}", "{period: -6 h, axis: [0, 0, 1]}",
                          "{period: 6 h, axis: [0, 0, 0]}", "{period: 6 h, axis: [0, 1]}",
                          "{vector: [1e-4 rad/s, 0 rad/s]}", "{vector: [0 rad/s, 0 rad/s, 1 m]}",
                          "{period: 6 h, axis: [0, 0, 1], vector: [0 rad/s, 0 rad/s, 1e-4 rad/s]}"})
    EXPECT_THROW(parse(bad), ConfigError) << bad;
  // An empty map is no spin: scene.resolved.yaml of a run without one holds
  // `initial_spin: {}`, and must read back as the same run.
  EXPECT_FALSE(parse("{}"));
}

TEST(InitialSpin, RigidRotationAboutTheCentreOfMass) {
  ParticleArrays p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) p.add_sphere(5 + 10 * u(rng), 10 * u(rng), 10 * u(rng), 1 + 0.5 * u(rng), 1e3 * (2 + u(rng)));
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = 0.01 + 1e-3 * u(rng);  // drift plus jitter
  double v0[3];
  p.centre_of_mass_velocity(v0);
  const SpinVector w{2e-4, -1e-4, 3e-4};
  set_rigid_rotation(p, w);
  const RotationState s = rotation_state(p.mass, p.radius, as_matrix(p.x, p.y, p.z), as_matrix(p.vx, p.vy, p.vz),
                                         as_matrix(p.wx, p.wy, p.wz));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.velocity[k], v0[k], 1e-15);  // centre of mass moves on
  const Eigen::Vector3d omega(w[0], w[1], w[2]);
  const Eigen::Vector3d L = s.inertia * omega;
  EXPECT_LT((s.angular_momentum - L).norm(), 1e-12 * L.norm());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x[i], p.y[i], p.z[i]) - s.centre;
    const Eigen::Vector3d expect = s.velocity + omega.cross(d);
    EXPECT_NEAR(p.vx[i], expect[0], 1e-15);
    EXPECT_NEAR(p.vy[i], expect[1], 1e-15);
    EXPECT_NEAR(p.vz[i], expect[2], 1e-15);
    EXPECT_EQ(p.wz[i], w[2]);
  }
}

TEST(InitialSpin, FlybyStartsRigidlyRotating) {
  const fs::path dir = flyby_test::fresh_dir("flyby_initial_spin", "flyby_initial_spin_aggregate");
  // 12 h about a tilted axis, well below break-up (~2-3 h for this density); 3 minutes
  // of flyby from -1 h, where the tide is a percent of the surface gravity.
  const double period = 12 * constants::hour;
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 0, 2).normalized();
  const Eigen::Vector3d omega = 2 * constants::pi / period * axis;
  const fs::path dem = flyby_test::run_stage(
      flyby_test::tiny_scene(dir, "  start_time: -1 h\n  initial_spin: {period: 12 h, axis: [1, 0, 2]}\n", "-0.95 h"),
      "flyby", dir);
  ArtifactReader r(dem, "tidalfrag.dem", 1);
  const auto stored = r.read_doubles("initial_spin");
  ASSERT_EQ(stored.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(stored[k], omega[k], 1e-18);
  const auto m = r.read_doubles("particles/mass"), rad = r.read_doubles("particles/radius");
  const Matrix x = r.read_matrix("particles/position"), v = r.read_matrix("particles/velocity"),
               w = r.read_matrix("particles/spin");
  const RotationState s = rotation_state(m, rad, x, v, w);
  // At the start (first diagnostics sample, before any step) L = I omega.
  const Eigen::Vector3d L0(r.read_doubles("diagnostics/angular_momentum_x")[0],
                           r.read_doubles("diagnostics/angular_momentum_y")[0],
                           r.read_doubles("diagnostics/angular_momentum_z")[0]);
  const Eigen::Vector3d L_expected = s.inertia * omega;  // the pile barely deforms in 3 min
  EXPECT_LT((L0 - L_expected).norm(), 0.01 * L_expected.norm()) << L0.transpose() << " vs " << L_expected.transpose();
  // Three minutes on it still turns as one body at the requested rate: the angular
  // velocity I^-1 L, and every sphere's velocity close to omega x r.
  const Eigen::Vector3d omega_end = s.inertia.ldlt().solve(s.angular_momentum);
  EXPECT_LT((omega_end - omega).norm(), 0.02 * omega.norm()) << omega_end.transpose();
  double residual = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(x(i, 0), x(i, 1), x(i, 2)) - s.centre;
    const Eigen::Vector3d u = Eigen::Vector3d(v(i, 0), v(i, 1), v(i, 2)) - s.velocity;
    residual += m[i] * (u - omega.cross(d)).squaredNorm();
    scale += m[i] * omega.cross(d).squaredNorm();
  }
  std::printf("rigid-rotation residual after 3 min: %.3g of the rotational speed\n", std::sqrt(residual / scale));
  EXPECT_LT(std::sqrt(residual / scale), 0.05);
  EXPECT_EQ(r.read_doubles("fragments/mass").size(), 1u);  // still one body
}
