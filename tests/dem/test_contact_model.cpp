// Single-contact physics of the soft-sphere model (docs/model.md section 4).
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"

using namespace tidalfrag::dem;
using namespace tidalfrag::dem::testing;

namespace {

// Head-on collision of two equal spheres; returns v_out / v_in.
double measured_restitution(double eps_N) {
  ParticleArrays p;
  p.add_sphere(-0.11, 0.0, 0.0, 0.1, 1.0);
  p.add_sphere(0.11, 0.0, 0.0, 0.1, 1.0);
  p.vx[0] = 0.1;
  p.vx[1] = -0.1;
  MaterialParameters m;
  m.k_N = 1e5;
  m.eps_N = eps_N;
  Simulation sim(p, m, contact_only({}));
  sim.advance_to(0.5);  // 0.2 s to meet, contact ~10 ms, then apart
  const auto& q = sim.particles();
  EXPECT_GT(q.x[1] - q.x[0], 0.2) << "spheres must have separated";
  return (q.vx[1] - q.vx[0]) / 0.2;
}

struct Bed {
  // A 1 kg, 0.1 m sphere resting on a fixed 100 m sphere (mass 1e20 kg) under a
  // 9.81 m/s^2 pull toward the bed's centre (acting on the small sphere only).
  static constexpr double r = 0.1, R = 100.0, g = 9.81, k = 1e6;
  static Simulation make(MaterialParameters m, DemEffects effects, double vx, double wy,
                         double wz) {
    ParticleArrays p;
    const double overlap = g * 1.0 / k;
    p.add_sphere(0.0, 0.0, R + r - overlap, r, 1.0);
    p.add_sphere(0.0, 0.0, 0.0, R, 1e20);
    p.vx[0] = vx;
    p.wy[0] = wy;
    p.wz[0] = wz;
    m.k_N = k;
    Simulation sim(p, m, contact_only(std::move(effects)));
    sim.add_external_field(std::make_shared<LambdaField>(
        [](double, const ParticleArrays& q, double* ax, double* ay, double* az) {
          const double d = std::sqrt(q.x[0] * q.x[0] + q.y[0] * q.y[0] + q.z[0] * q.z[0]);
          ax[0] -= g * q.x[0] / d;
          ay[0] -= g * q.y[0] / d;
          az[0] -= g * q.z[0] / d;
        }));
    return sim;
  }
  static double speed(const Simulation& s) {
    const auto& q = s.particles();
    return std::sqrt(q.vx[0] * q.vx[0] + q.vy[0] * q.vy[0] + q.vz[0] * q.vz[0]);
  }
};

}  // namespace

TEST(ContactModel, HeadOnRestitutionMatchesEpsN055) {
  EXPECT_NEAR(measured_restitution(0.55) / 0.55, 1.0, 0.01);
}

TEST(ContactModel, HeadOnRestitutionMatchesEpsN09) {
  EXPECT_NEAR(measured_restitution(0.9) / 0.9, 1.0, 0.01);
}

TEST(ContactModel, SlidingSphereRollsAtFiveSeventhsOfItsSpeed) {
  MaterialParameters m;
  m.mu_S = 0.5;
  Simulation sim = Bed::make(m, {DemEffect::friction}, 1.0, 0.0, 0.0);
  sim.advance_to(0.4);  // sliding ends after 2 v0 / (7 mu g) = 0.058 s
  const auto& q = sim.particles();
  EXPECT_NEAR(Bed::speed(sim) / (5.0 / 7.0), 1.0, 0.02);
  // Rolling without slipping: contact-point speed ~ 0.
  EXPECT_NEAR(q.wy[0] * Bed::r / q.vx[0], 1.0, 0.02);
}

TEST(ContactModel, RollingResistanceStopsARollingSphere) {
  MaterialParameters m;
  {
    Simulation free_roll = Bed::make(m, {DemEffect::friction}, 1.0, 1.0 / Bed::r, 0.0);
    free_roll.advance_to(1.0);
    EXPECT_GT(Bed::speed(free_roll), 0.99) << "without rolling resistance it keeps rolling";
  }
  Simulation sim = Bed::make(m, {DemEffect::friction, DemEffect::rolling}, 1.0, 1.0 / Bed::r, 0.0);
  sim.advance_to(1.0);  // cap mu_R beta R_r m g decelerates at ~3.7 m/s^2
  EXPECT_LT(Bed::speed(sim), 1e-3);
  EXPECT_LT(std::fabs(sim.particles().wy[0]) * Bed::r, 1e-3);
}

TEST(ContactModel, TwistingResistanceStopsASpinAboutTheNormal) {
  MaterialParameters m;
  {
    Simulation free_spin = Bed::make(m, {DemEffect::friction, DemEffect::rolling}, 0.0, 0.0, 10.0);
    free_spin.advance_to(1.0);
    EXPECT_GT(free_spin.particles().wz[0], 9.9) << "friction and rolling do not resist twisting";
  }
  Simulation sim = Bed::make(m, {DemEffect::friction, DemEffect::rolling, DemEffect::twisting}, 0.0, 0.0, 10.0);
  sim.advance_to(1.0);  // cap mu_T mu_S beta R_r m g stops it in ~0.13 s
  EXPECT_LT(std::fabs(sim.particles().wz[0]), 1e-2);
}

namespace {
// Two touching spheres pulled apart by a force ramped up to `fraction` of the
// cohesive force c_p (2 beta R_r)^2; returns the final gap (negative = overlapping).
double gap_after_pull(double fraction) {
  const double r = 0.1, c_p = 1000.0, beta = 0.5;
  const double rr = r * r / (2 * r);
  const double f_cohesion = c_p * (2 * beta * rr) * (2 * beta * rr);
  MaterialParameters m;
  m.k_N = 1e4;
  m.beta = beta;
  m.cohesion = c_p;
  ParticleArrays p;
  const double x0 = f_cohesion / m.k_N;  // equilibrium overlap without pull
  p.add_sphere(-r + 0.5 * x0, 0, 0, r, 1.0);
  p.add_sphere(r - 0.5 * x0, 0, 0, r, 1.0);
  Simulation sim(p, m, contact_only({DemEffect::cohesion}));
  const double pull = fraction * f_cohesion, ramp = 2.0;
  sim.add_external_field(std::make_shared<LambdaField>(
      [=](double t, const ParticleArrays&, double* ax, double*, double*) {
        const double f = pull * std::min(1.0, t / ramp);
        ax[0] -= f;
        ax[1] += f;
      }));
  sim.advance_to(4.0);
  const auto& q = sim.particles();
  return (q.x[1] - q.x[0]) - 2 * r;
}
}  // namespace

TEST(ContactModel, CohesionHoldsBelowItsForce) { EXPECT_LT(gap_after_pull(0.95), 0.0); }

TEST(ContactModel, CohesionBreaksAboveItsForce) { EXPECT_GT(gap_after_pull(1.05), 0.01); }
