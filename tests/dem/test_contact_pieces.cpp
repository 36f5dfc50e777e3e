// Each contact piece of dem/engine/contact/ alone, for one pair, against a hand calculation
// of its force (or torque) and stored energy.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "dem/engine/contact/cohesion.hpp"
#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/normal.hpp"
#include "dem/engine/contact/rolling.hpp"
#include "dem/engine/contact/tangential.hpp"
#include "dem/engine/contact/twisting.hpp"
#include "dem/engine/contact_engine.hpp"
#include "dem/engine/material.hpp"
#include "dem/engine/particles.hpp"

using namespace tidalfrag::dem::contact;

namespace {

// Damping factor written out as in Schwartz et al. 2012: c = 2 |ln e| sqrt(k m / (pi^2 + ln^2 e)).
double hand_coefficient(double k, double m, double eps) {
  const double l = std::log(eps);
  return 2.0 * std::fabs(l) * std::sqrt(k * m / (M_PI * M_PI + l * l));
}

}  // namespace

TEST(ContactPieces, DampingGivesTheRestitutionOfADampedOscillator) {
  for (double eps : {0.1, 0.55, 0.9}) {
    const ViscousDamping d(eps);
    const double k = 1e5, m = 0.5;
    EXPECT_NEAR(d.coefficient(k, m), hand_coefficient(k, m, eps), 1e-12 * hand_coefficient(k, m, eps));
    // Linear oscillator with damping ratio zeta = c / (2 sqrt(k m)): after one half
    // period the speed is reduced by exp(-pi zeta / sqrt(1 - zeta^2)).
    const double zeta = d.coefficient(k, m) / (2.0 * std::sqrt(k * m));
    EXPECT_NEAR(std::exp(-M_PI * zeta / std::sqrt(1.0 - zeta * zeta)), eps, 1e-12);
    EXPECT_DOUBLE_EQ(d.force(k, m, 0.2), -0.2 * d.coefficient(k, m));
  }
  EXPECT_EQ(ViscousDamping(1.0).coefficient(1e5, 1.0), 0.0);
  EXPECT_EQ(ViscousDamping::stored_energy(), 0.0);
  EXPECT_EQ(ViscousDamping::history_width, 0);
}

TEST(ContactPieces, NormalSpringForceAndEnergy) {
  const NormalSpring normal{1e5, ViscousDamping(0.55)};
  const double overlap = 1e-3, mu = 0.5, approach = 0.1;
  EXPECT_NEAR(normal.force(overlap, normal.dashpot(mu), approach), 1e5 * 1e-3 + hand_coefficient(1e5, 0.5, 0.55) * 0.1, 1e-10);
  EXPECT_NEAR(normal.force(overlap, normal.dashpot(mu), -approach), 100.0 - hand_coefficient(1e5, 0.5, 0.55) * 0.1, 1e-10);
  EXPECT_DOUBLE_EQ(normal.stored_energy(overlap), 0.05);  // k x^2 / 2
  EXPECT_EQ(NormalSpring::history_width, 0);
}

TEST(ContactPieces, TangentialSpringForceTorqueEnergyAndCoulombCap) {
  const TangentialSpring t{1e4, 1.0, ViscousDamping(0.55)};
  const double n[3] = {0.0, 0.0, 1.0};
  const double ut[3] = {0.01, 0.0, 0.0}, ud[3] = {0.02, 0.0, 0.0};
  const double c = hand_coefficient(1e4, 0.5, 0.55);
  // Below the cap: spring stretched by ut dt = 1e-3 m.
  double s[3] = {0.0, 0.0, 0.0}, ft[3];
  EXPECT_DOUBLE_EQ(t.dashpot(0.5), c);
  t.force(n, ut, ud, t.dashpot(0.5), 100.0, 0.1, s, ft);
  EXPECT_NEAR(s[0], 1e-3, 1e-15);
  EXPECT_NEAR(ft[0], -1e4 * 1e-3 - c * 0.02, 1e-12);
  EXPECT_EQ(ft[1], 0.0);
  EXPECT_EQ(ft[2], 0.0);
  EXPECT_NEAR(t.stored_energy(s), 0.5 * 1e4 * 1e-6, 1e-15);
  // Torques of ft at l_i = 0.1, l_j = 0.2 along n: r x F = l (0, F_x, 0) on both.
  double ti[3], tj[3];
  TangentialSpring::torques(n, ft, 0.1, 0.2, ti, tj);
  EXPECT_NEAR(ti[1], 0.1 * ft[0], 1e-15);
  EXPECT_NEAR(tj[1], 0.2 * ft[0], 1e-15);
  EXPECT_EQ(ti[0], 0.0);
  EXPECT_EQ(ti[2], 0.0);
  // Above the cap (|F_N| = 5 N, mu_S = 1): |F_T| = 5 N and the spring is reset to the
  // stretch that gives it, s = -(F_T + c u) / k.
  double s2[3] = {0.0, 0.0, 0.0}, ft2[3];
  t.force(n, ut, ud, c, 5.0, 0.1, s2, ft2);
  EXPECT_NEAR(ft2[0], -5.0, 1e-12);
  EXPECT_NEAR(s2[0], -(-5.0 + c * 0.02) / 1e4, 1e-15);
  // A stored stretch with a normal component is rotated into the tangent plane at its length.
  double s3[3] = {3e-4, 0.0, 4e-4}, ft3[3];
  const double still[3] = {0.0, 0.0, 0.0};
  t.force(n, still, still, c, 100.0, 0.1, s3, ft3);
  EXPECT_NEAR(s3[0], 5e-4, 1e-15);
  EXPECT_EQ(s3[2], 0.0);
  EXPECT_NEAR(ft3[0], -5.0, 1e-12);
  EXPECT_EQ(TangentialSpring::history_width, 3);
}

TEST(ContactPieces, RollingSpringTorqueEnergyAndCap) {
  const RollingSpring r{1e5, 1.05, 0.5, ViscousDamping(0.55)};
  const double n[3] = {0.0, 0.0, 1.0};
  const double rr = 0.05, I_red = 0.002;  // two 0.1 m, 1 kg spheres: R_r = 0.05 m, I = 0.004 kg m^2 each
  const double kr = 1e5 * 0.025 * 0.025;  // k_N (beta R_r)^2 = 62.5 N m
  EXPECT_DOUBLE_EQ(r.stiffness(rr), kr);
  const double c = hand_coefficient(kr, I_red, 0.55);
  const double wr[3] = {0.0, 1.0, 0.0}, wrd[3] = {0.0, 0.5, 0.0};
  double th[3] = {0.0, 0.0, 0.0}, m[3];
  EXPECT_NEAR(r.dashpot(rr, I_red), c, 1e-15);
  r.torque(n, wr, wrd, rr, r.dashpot(rr, I_red), 100.0, 1e-3, th, m);
  EXPECT_NEAR(th[1], 1e-3, 1e-15);
  EXPECT_NEAR(m[1], -kr * 1e-3 - c * 0.5, 1e-12);
  EXPECT_EQ(m[0], 0.0);
  EXPECT_NEAR(r.stored_energy(rr, th), 0.5 * kr * 1e-6, 1e-15);
  // Cap mu_R beta R_r |F_N| = 1.05 * 0.025 * 1 N.
  double th2[3] = {0.0, 0.0, 0.0}, m2[3];
  r.torque(n, wr, wrd, rr, c, 1.0, 1e-3, th2, m2);
  EXPECT_NEAR(m2[1], -1.05 * 0.025, 1e-14);
  EXPECT_NEAR(th2[1], -(m2[1] + c * 0.5) / kr, 1e-15);
  EXPECT_EQ(RollingSpring::history_width, 3);
}

TEST(ContactPieces, TwistingSpringTorqueEnergyAndCap) {
  const TwistingSpring t{2e4, 1.3, 1.0, 0.5, ViscousDamping(0.55)};
  const double rr = 0.05, I_red = 0.002;
  const double kt = 2.0 * 2e4 * 0.025 * 0.025;  // 2 k_S (beta R_r)^2 = 25 N m
  EXPECT_DOUBLE_EQ(t.stiffness(rr), kt);
  const double c = hand_coefficient(kt, I_red, 0.55);
  double th = 0.0;
  EXPECT_NEAR(t.dashpot(rr, I_red), c, 1e-15);
  const double m = t.torque(2.0, 1.0, rr, t.dashpot(rr, I_red), 100.0, 1e-3, th);
  EXPECT_NEAR(th, 2e-3, 1e-15);
  EXPECT_NEAR(m, -kt * 2e-3 - c * 1.0, 1e-12);
  EXPECT_NEAR(t.stored_energy(rr, th), 0.5 * kt * 4e-6, 1e-15);
  // Cap mu_T mu_S beta R_r |F_N| = 1.3 * 1 * 0.025 * 1 N.
  double th2 = 0.0;
  const double m2 = t.torque(2.0, 1.0, rr, c, 1.0, 1e-3, th2);
  EXPECT_NEAR(m2, -1.3 * 0.025, 1e-14);
  EXPECT_NEAR(th2, -(m2 + c * 1.0) / kt, 1e-15);
  EXPECT_EQ(TwistingSpring::history_width, 1);
}

TEST(ContactPieces, CohesionForceAndEnergy) {
  const Cohesion coh{100.0, 0.5};
  const double ri = 0.1, rj = 0.2;
  const double br2 = 2.0 * 0.5 * (0.02 / 0.3);  // 2 beta R_r
  EXPECT_NEAR(coh.force(ri, rj, ri + rj), 100.0 * br2 * br2, 1e-12);
  EXPECT_NEAR(coh.stored_energy(ri, rj, 1e-3), -100.0 * br2 * br2 * 1e-3, 1e-15);
  EXPECT_EQ(Cohesion::history_width, 0);
}

// ---- Cohesion against the hand calculation --------------------------------------------
// docs/model.md section 4, the component table, row "cohesion": while two spheres touch
// (overlap x = r_i + r_j - d > 0) the piece pulls i towards j with
//   F_C = c_p (2 beta R_r)^2,   R_r = r_i r_j / (r_i + r_j)                        (4.C)
// whatever the overlap, and stores -c_p (2 beta R_r)^2 x. At d >= r_i + r_j the pair is
// not in contact (the engine's cut-off, dem/engine/contact_engine.cpp) and the pull is zero.
namespace {

constexpr double kCohesion = 400.0;  // c_p, Pa (the C5.2 preset)
constexpr double kBeta = 0.7;        // phi38 preset
constexpr double kRi = 0.25, kRj = 0.5;  // m: r_i + r_j = 0.75 exactly in binary

// Eq. (4.C), written out.
double hand_cohesion(double ri, double rj) {
  const double reduced_radius = ri * rj / (ri + rj);
  const double side = 2.0 * kBeta * reduced_radius;  // 2 beta R_r
  return kCohesion * side * side;
}

Cohesion cohesion_piece() {
  tidalfrag::dem::ResolvedMaterial m;
  m.input.cohesion = kCohesion;
  m.input.beta = kBeta;
  return Cohesion::from(m);
}

// The pair as the kernel would see it at overlap x, i at the origin and j along +x, at rest.
PairKinematics pair_at_overlap(double x) {
  PairKinematics k{};
  k.n[0] = 1.0;
  k.ri = kRi;
  k.rj = kRj;
  k.s = kRi + kRj;
  k.overlap = x;
  k.li = kRi - 0.5 * x;
  k.lj = kRj - 0.5 * x;
  k.reduced_radius = kRi * kRj / (kRi + kRj);
  return k;
}

}  // namespace

TEST(ContactPieces, CohesionPullWithOverlapIsTheHandValue) {
  // R_r = 0.25 * 0.5 / 0.75 = 1/6 m; 2 beta R_r = 0.2333.. m; F_C = 400 * 0.05444.. = 21.78 N.
  const double expected = hand_cohesion(kRi, kRj);
  EXPECT_NEAR(expected, 400.0 * (1.4 / 6.0) * (1.4 / 6.0), 1e-12 * expected);
  const Cohesion coh = cohesion_piece();
  for (const double x : {1e-3, 1e-2, 0.05}) {  // 0.4%, 4% and 20% of the smaller radius
    PairLoad load;
    double unused = 0.0;
    coh.apply(pair_at_overlap(x), &unused, &unused, 1e-3, load);
    EXPECT_NEAR(load.fn, expected, 1e-12 * expected) << "overlap " << x;  // +: towards j
    EXPECT_EQ(load.normal_magnitude, 0.0);  // not a normal law: no Coulomb cap from it
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(load.ft[a], 0.0);
      EXPECT_EQ(load.ti[a], 0.0);
      EXPECT_EQ(load.tj[a], 0.0);
    }
    // Stored energy -F_C x (the work of the constant pull over the overlap).
    const PairGeometry g{kRi, kRj, x, kRi * kRj / (kRi + kRj)};
    EXPECT_NEAR(coh.energy(g, &unused), -expected * x, 1e-12 * expected * x);
  }
  // Equal spheres: R_r = r/2, F_C = c_p (beta r)^2.
  const double r = 0.1;
  EXPECT_NEAR(coh.force(r, r, 2 * r), kCohesion * (kBeta * r) * (kBeta * r), 1e-12 * hand_cohesion(r, r));
}

TEST(ContactPieces, CohesionPullAtTheContactEdgeIsTheFullHandValue) {
  // The law has no ramp: at an overlap of 1e-12 m (the spheres just touch) the pull is
  // already the full F_C of eq. (4.C), and the stored energy goes to zero with x.
  const double expected = hand_cohesion(kRi, kRj);
  const Cohesion coh = cohesion_piece();
  PairLoad load;
  double unused = 0.0;
  coh.apply(pair_at_overlap(1e-12), &unused, &unused, 1e-3, load);
  EXPECT_NEAR(load.fn, expected, 1e-12 * expected);
  const PairGeometry g{kRi, kRj, 1e-12, kRi * kRj / (kRi + kRj)};
  EXPECT_NEAR(coh.energy(g, &unused), -expected * 1e-12, 1e-12 * expected * 1e-12);
  const PairGeometry apart{kRi, kRj, 0.0, kRi * kRj / (kRi + kRj)};
  EXPECT_EQ(coh.energy(apart, &unused), 0.0);
}

namespace {

constexpr double kMi = 2.0, kMj = 3.0;  // kg

// The x accelerations of i and j that the contact engine gives the pair at rest, i at the
// origin and j at (d, 0, 0), with the optional pieces `effects` on (the normal spring
// always acts; k_N = 2e4 N/m makes its push at x = 1e-3 m about the size of F_C, so the
// difference of two runs keeps the pull to the last bits).
std::array<double, 2> engine_acceleration(double d, const tidalfrag::dem::DemEffects& effects) {
  using namespace tidalfrag::dem;
  ParticleArrays p;
  p.add_sphere(0.0, 0.0, 0.0, kRi, kMi);
  p.add_sphere(d, 0.0, 0.0, kRj, kMj);
  MaterialParameters m;
  m.k_N = 2e4;
  m.cohesion = kCohesion;
  m.beta = kBeta;
  ContactEngine engine(resolve_material(m, p), effects, 0.05, 1);  // skin 0.05 m: the pair is listed
  engine.rebuild(p, {0, 1});
  EXPECT_EQ(engine.neighbours().pair_count(), 1u);
  std::vector<double> a[6];
  for (auto& v : a) v.assign(2, 0.0);  // previous accelerations: none (nothing moves)
  engine.compute(p, 1e-4, a[0].data(), a[1].data(), a[2].data(), a[3].data(), a[4].data(), a[5].data());
  for (int c = 1; c < 6; ++c) {
    EXPECT_EQ(a[c][0], 0.0);
    EXPECT_EQ(a[c][1], 0.0);
  }
  return {a[0][0], a[0][1]};
}

}  // namespace

// The pull the engine applies, as (cohesion on) - (cohesion off) times the mass, against
// eq. (4.C): inside contact (overlap 1e-3 m and 1e-9 m) F_C on i towards j and -F_C on j.
TEST(ContactPieces, CohesionInTheEngineIsTheHandValueWhileTouching) {
  const double expected = hand_cohesion(kRi, kRj);
  for (const double x : {1e-3, 1e-9}) {
    const double d = kRi + kRj - x;
    const auto with = engine_acceleration(d, {tidalfrag::dem::DemEffect::cohesion});
    const auto without = engine_acceleration(d, {});
    EXPECT_LT(without[0], 0.0) << "the normal spring pushes i away from j";
    EXPECT_NEAR((with[0] - without[0]) * kMi, expected, 1e-12 * expected) << "overlap " << x;
    EXPECT_NEAR((with[1] - without[1]) * kMj, -expected, 1e-12 * expected) << "overlap " << x;
  }
}

// At the cut-off (centre distance exactly r_i + r_j, zero overlap) and beyond it (gaps
// inside the neighbour skin) the pair is not in contact: no pull, no force at all.
TEST(ContactPieces, CohesionInTheEngineIsZeroAtAndBeyondContact) {
  for (const double gap : {0.0, 1e-9, 1e-3, 0.04}) {
    const auto with = engine_acceleration(kRi + kRj + gap, {tidalfrag::dem::DemEffect::cohesion});
    EXPECT_EQ(with[0], 0.0) << "gap " << gap;
    EXPECT_EQ(with[1], 0.0) << "gap " << gap;
  }
}
