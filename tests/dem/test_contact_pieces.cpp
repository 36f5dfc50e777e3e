// Each contact piece of dem/engine/contact/ alone, for one pair, against a hand calculation
// of its force (or torque) and stored energy.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/engine/contact/cohesion.hpp"
#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/normal.hpp"
#include "dem/engine/contact/rolling.hpp"
#include "dem/engine/contact/tangential.hpp"
#include "dem/engine/contact/twisting.hpp"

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
