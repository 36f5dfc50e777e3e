// The Hertz normal law (dem/engine/contact/hertz.hpp, docs/model.md section 4): its
// force and stored energy against the hand formulas, energy conservation of an elastic
// head-on pair in the engine, its contact time against the analytic Hertz value, and
// the scene key that selects it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/config.hpp"
#include "dem/engine/contact/hertz.hpp"
#include "dem/scene/engine_sections.hpp"
#include "dem_test_support.hpp"

using namespace tidalfrag;
using namespace tidalfrag::dem;
using namespace tidalfrag::dem::contact;
using namespace tidalfrag::dem::testing;

namespace {

constexpr double kModulus = 1e7;     // E* (Pa)
constexpr double kRadius = 0.1;      // m, both spheres
constexpr double kMass = 1.0;        // kg, both spheres
constexpr double kApproach = 0.2;    // m/s, relative
constexpr double kReducedRadius = 0.5 * kRadius, kReducedMass = 0.5 * kMass;

// Analytic elastic Hertz contact time of the pair: 2.87 (m*^2 / (R* E*^2 v))^(1/5).
double hand_contact_time() {
  return 2.87 * std::pow(kReducedMass * kReducedMass / (kReducedRadius * kModulus * kModulus * kApproach), 0.2);
}

MaterialParameters hertz_material(double eps_N) {
  MaterialParameters m;
  m.normal_law = "hertz";
  m.effective_modulus = kModulus;
  m.eps_N = eps_N;
  m.k_N = 1e5;  // the tangential springs' (unused here)
  m.expected_max_speed = kApproach;
  return m;
}

// Two equal spheres just apart, approaching head-on at kApproach.
Simulation head_on_pair(double eps_N, double steps_per_contact) {
  ParticleArrays p;
  p.add_sphere(-kRadius - 1e-4, 0.0, 0.0, kRadius, kMass);
  p.add_sphere(kRadius + 1e-4, 0.0, 0.0, kRadius, kMass);
  p.vx[0] = 0.5 * kApproach;
  p.vx[1] = -0.5 * kApproach;
  SimulationOptions o = contact_only({});
  o.time_step = hand_contact_time() / steps_per_contact;
  return Simulation(p, hertz_material(eps_N), o);
}

}  // namespace

TEST(HertzNormal, ForceAndDashpotAgainstTheHandFormula) {
  const HertzSpring hertz{kModulus, ViscousDamping(0.55)};
  const double x = 1e-4, K = hertz.stiffness(kReducedRadius);
  // F = (4/3) E* sqrt(R*) x^(3/2).
  const double elastic = 4.0 / 3.0 * kModulus * std::sqrt(kReducedRadius) * std::pow(x, 1.5);
  EXPECT_NEAR(HertzSpring::force(x, K, 0.0, 0.0), elastic, 1e-12 * elastic);
  // Dashpot sqrt(5/6) f(eps) sqrt(S_n mu) v_n with S_n = 2 E* sqrt(R* x).
  const double l = std::log(0.55), f = 2.0 * std::fabs(l) / std::sqrt(M_PI * M_PI + l * l);
  const double s_n = 2.0 * kModulus * std::sqrt(kReducedRadius * x);
  const double dashpot = std::sqrt(5.0 / 6.0) * f * std::sqrt(s_n * kReducedMass) * 0.1;
  const double c0 = hertz.dashpot(kReducedMass, kReducedRadius);
  EXPECT_NEAR(HertzSpring::force(x, K, c0, 0.1), elastic + dashpot, 1e-12 * (elastic + dashpot));
  EXPECT_EQ(HertzSpring::history_width, 0);
}

TEST(HertzNormal, StoredEnergyIsTheWorkOfTheElasticForce) {
  const HertzSpring hertz{kModulus, ViscousDamping(1.0)};
  const double x = 2e-4;
  // (8/15) E* sqrt(R*) x^(5/2), and its derivative is the force.
  const double energy = 8.0 / 15.0 * kModulus * std::sqrt(kReducedRadius) * std::pow(x, 2.5);
  EXPECT_NEAR(hertz.stored_energy(kReducedRadius, x), energy, 1e-12 * energy);
  const double h = 1e-9;
  const double slope = (hertz.stored_energy(kReducedRadius, x + h) - hertz.stored_energy(kReducedRadius, x - h)) / (2 * h);
  const double force = HertzSpring::force(x, hertz.stiffness(kReducedRadius), 0.0, 0.0);
  EXPECT_NEAR(slope, force, 1e-6 * force);
}

TEST(HertzNormal, ElasticHeadOnPairConservesEnergyAndRebounds) {
  Simulation sim = head_on_pair(1.0, 200.0);
  const double e0 = sim.diagnostics().total_energy();
  double worst = 0.0;
  bool touched = false;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    const Diagnostics d = sim.diagnostics();
    touched = touched || d.contact_count > 0;
    worst = std::max(worst, std::fabs(d.total_energy() - e0) / e0);
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(worst, 1e-4) << "kinetic + Hertz energy drifts through the contact";
  const auto& q = sim.particles();
  ASSERT_GT(q.x[1] - q.x[0], 2.0 * kRadius) << "the spheres must have separated";
  std::printf("# elastic Hertz pair, 200 steps per contact: worst |dE|/E %.2e, restitution %.9f\n", worst,
              (q.vx[1] - q.vx[0]) / kApproach);
  EXPECT_NEAR((q.vx[1] - q.vx[0]) / kApproach, 1.0, 1e-6);
}

TEST(HertzNormal, ContactTimeMatchesTheAnalyticHertzValue) {
  Simulation sim = head_on_pair(1.0, 2000.0);
  // The engine's own contact time (the lightest pair at expected_max_speed) is the formula.
  EXPECT_NEAR(sim.material().contact_time, hand_contact_time(), 1e-9 * hand_contact_time());
  double start = -1.0, end = -1.0;
  while (end < 0.0 && sim.step_count() < 100000) {
    sim.step();
    const bool touching = !sim.contacts().empty();
    if (touching && start < 0.0) start = sim.time();
    if (!touching && start >= 0.0) end = sim.time();
  }
  ASSERT_GT(end, 0.0);
  std::printf("# Hertz contact time: measured %.6e s, 2.87 (m*^2/(R* E*^2 v))^(1/5) = %.6e s, ratio %.5f\n",
              end - start, hand_contact_time(), (end - start) / hand_contact_time());
  // 2.87 rounds the exact 2.868; the step resolves 1/2000 of the contact.
  EXPECT_NEAR((end - start) / hand_contact_time(), 1.0, 2e-3);
}

TEST(HertzNormal, SceneKeySelectsTheLawAndNamesTheAllowedValues) {
  auto root = ConfigNode::load_string("material: {normal_law: hertz}\nother: {normal_law: hooke}\n");
  EXPECT_EQ(read_material(root.child("material")).normal_law, "hertz");
  EXPECT_EQ(read_material(ConfigNode::load_string("material: {}\n").child("material")).normal_law, "linear");
  try {
    read_material(root.child("other"));
    FAIL() << "normal_law: hooke must be refused";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("linear"), std::string::npos) << m;
    EXPECT_NE(m.find("hertz"), std::string::npos) << m;
  }
}
