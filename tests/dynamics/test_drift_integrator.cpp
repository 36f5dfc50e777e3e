// The drift ODE against its closed forms (docs/model.md section 9).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"
#include "dynamics/drift_integrator.hpp"

using namespace tidalfrag::dynamics;
namespace c = tidalfrag::constants;

namespace {

DriftProblem single_phase(DriftBody body, IsmPhase phase, DriftEffects effects, double age,
                          double v0 = 0.0) {
  DriftProblem p;
  p.body = body;
  p.heating = {1e4, c::Gyr};
  p.effects = effects;
  phase.residence_fraction = 1.0;
  p.phases = {phase};
  p.history = {{0.0, age, 0}};
  p.initial_speed = v0;
  p.age = age;
  return p;
}

const DriftBody kOumuamua{100.0, 10.0, 1000.0};
const DriftEffects kDragOnly{DriftEffect::galactic_heating, DriftEffect::gas_drag};
const DriftEffects kAlfvenOnly{DriftEffect::galactic_heating, DriftEffect::alfven_wing};

}  // namespace

TEST(DriftIntegrator, GasDragAloneConvergesToClosedForm) {
  // n = 1e10: e-folding ~0.65 Gyr, so 30 Gyr is far past any memory of v0.
  const IsmPhase cloud{"cloud", 1e10, 0.0, 1e3, 1.0};
  const double v_closed = gas_drag_terminal_speed(kOumuamua, 1e10, 1.0, {1e4, c::Gyr});
  for (double v0 : {0.0, 1e5}) {
    const auto r = integrate_drift(single_phase(kOumuamua, cloud, kDragOnly, 30 * c::Gyr, v0),
                                   IntegratorSettings{}, {30 * c::Gyr});
    EXPECT_NEAR(r.final_speed / v_closed, 1.0, 1e-6) << "v0 = " << v0;
    EXPECT_NEAR(r.reference_terminal_speed / v_closed, 1.0, 1e-12);
    EXPECT_NEAR(r.final_speed / 1e3, 9.8, 0.05);
  }
}

TEST(DriftIntegrator, AlfvenAloneConvergesToPapersCases) {
  // B = 1 nT -> 7.9 v_d0, 3 nT -> 2.6 v_d0. The energy relaxes at 2 k_alfven
  // (62 Gyr for 1 nT), so integrate 25 relaxation times.
  for (auto [B, ratio] : {std::pair{1e-9, 7.9}, std::pair{3e-9, 2.6}, std::pair{1e-8, 0.79}}) {
    const IsmPhase p{"field", 0.0, B, 1e3, 1.0};
    const double relax = 1.0 / (2.0 * alfven_wing_coefficient(kOumuamua, B, 1e3));
    const double age = 25.0 * relax;
    const auto r = integrate_drift(single_phase(kOumuamua, p, kAlfvenOnly, age), IntegratorSettings{},
                                   {age});
    const double v_closed = alfven_terminal_speed(kOumuamua, B, 1e3, {1e4, c::Gyr});
    EXPECT_NEAR(r.final_speed / v_closed, 1.0, 1e-6) << "B = " << B;
    EXPECT_NEAR(r.final_speed / 1e4, ratio, 0.05);
  }
}

TEST(DriftIntegrator, AlfvenApproachAndTimeToTerminalMatchAnalyticSolution) {
  // de/dt = g - 2k e from 0: v = v_t (1 - exp(-2k t))^(1/2).
  const IsmPhase p{"field", 0.0, 1e-8, 1e3, 1.0};
  const double k2 = 2.0 * alfven_wing_coefficient(kOumuamua, 1e-8, 1e3);
  const double age = 10 * c::Gyr;
  const auto r = integrate_drift(single_phase(kOumuamua, p, kAlfvenOnly, age), IntegratorSettings{},
                                 uniform_times(age, 51), 0.01);
  const double vt = r.reference_terminal_speed;
  for (std::size_t i = 0; i < r.time.size(); ++i)
    EXPECT_NEAR(r.speed[i], vt * std::sqrt(1 - std::exp(-k2 * r.time[i])), 1e-6 * vt);
  const double t99 = -std::log(1 - 0.99 * 0.99) / k2;
  EXPECT_NEAR(r.time_to_terminal / t99, 1.0, 1e-2);
}

TEST(DriftIntegrator, HeatingAloneFollowsStellarDispersion) {
  const IsmPhase p{"none", 0.0, 0.0, 1e3, 1.0};
  const double age = 5 * c::Gyr;
  const auto r = integrate_drift(single_phase(kOumuamua, p, DriftEffects{DriftEffect::galactic_heating}, age),
                                 IntegratorSettings{}, uniform_times(age, 11));
  for (std::size_t i = 0; i < r.time.size(); ++i)
    EXPECT_NEAR(r.speed[i], 1e4 * std::sqrt(r.time[i] / c::Gyr), 1e-6 * 1e4);
  EXPECT_TRUE(std::isinf(r.reference_terminal_speed));
  EXPECT_TRUE(std::isnan(r.time_to_terminal));
}

TEST(DriftIntegrator, LossesWithoutHeatingDecayToZeroSafely) {
  // No heating: drag gives v = v0/(1 + k v0 t), the Alfven wing v = v0 exp(-k t).
  const double v0 = 1e4, age = 10 * c::Gyr;
  const IsmPhase cloud{"cloud", 1e12, 1e-8, 1e3, 1.0};
  // v falls to ~20 m/s (y ~ 4e-6), so the absolute tolerance on y must sit well below.
  IntegratorSettings fine;
  fine.absolute_tolerance = 1e-16;
  const auto drag = integrate_drift(single_phase(kOumuamua, cloud, DriftEffects{DriftEffect::gas_drag}, age, v0),
                                    fine, uniform_times(age, 21));
  const double kd = gas_drag_coefficient(kOumuamua, 1e12, 1.0);
  for (std::size_t i = 0; i < drag.time.size(); ++i) {
    EXPECT_GE(drag.speed[i], 0.0);
    EXPECT_NEAR(drag.speed[i] / (v0 / (1 + kd * v0 * drag.time[i])), 1.0, 1e-6);
  }
  const auto alf = integrate_drift(single_phase(kOumuamua, cloud, DriftEffects{DriftEffect::alfven_wing}, age, v0),
                                   IntegratorSettings{}, uniform_times(age, 21));
  const double ka = alfven_wing_coefficient(kOumuamua, 1e-8, 1e3);
  for (std::size_t i = 0; i < alf.time.size(); ++i)
    EXPECT_NEAR(alf.speed[i], v0 * std::exp(-ka * alf.time[i]), 1e-6 * v0);
  // At rest with nothing acting: stays exactly at rest.
  const DriftEffects dissipation{DriftEffect::gas_drag, DriftEffect::alfven_wing};
  const auto rest = integrate_drift(single_phase(kOumuamua, cloud, dissipation, age, 0.0),
                                    IntegratorSettings{}, {age});
  EXPECT_EQ(rest.final_speed, 0.0);
}

TEST(DriftIntegrator, StiffAndExtremeInputsWithEveryStepper) {
  // n = 1e12, B = 10 nT, 10 Gyr, starting at 1,000 km/s: converges to the combined
  // closed form with every stepper (the initial decay is ~1e5 times faster than the span).
  const IsmPhase cloud{"dense_cloud", 1e12, 1e-8, 1e3, 1.0};
  const auto problem = single_phase(kOumuamua, cloud, DriftEffects::all(), 10 * c::Gyr, 1e6);
  const double g = problem.heating.energy_gain_rate();
  const double v_closed = combined_terminal_speed(
      {gas_drag_coefficient(kOumuamua, 1e12, 1.0), alfven_wing_coefficient(kOumuamua, 1e-8, 1e3)}, g);
  for (const auto& stepper : known_steppers()) {
    IntegratorSettings s;
    s.stepper = stepper;
    const auto r = integrate_drift(problem, s, uniform_times(problem.age, 5));
    EXPECT_NEAR(r.final_speed / v_closed, 1.0, 1e-6) << stepper;
    EXPECT_TRUE(std::isfinite(r.time_to_terminal)) << stepper;
    EXPECT_LT(r.time_to_terminal, 1 * c::Gyr) << stepper;
  }
}

TEST(DriftIntegrator, KilometreBodiesKeepStellarLikeSpeeds) {
  // Paper: for a ~ c >= 1 km the terminal speed exceeds the stellar dispersion, so
  // such ISOs move like stars of their age; a 10 m body in a dense cloud does not.
  DriftProblem p;
  p.body = {1000.0, 1000.0, 1000.0};
  p.heating = {1e4, c::Gyr};
  p.phases = {{"warm", 1e6, 1e-9, 1e3, 0.6}, {"cold_neutral", 1e8, 1e-9, 1e3, 0.39},
              {"molecular_cloud", 1e10, 3e-9, 1e3, 0.01}};
  p.age = 5 * c::Gyr;
  p.history = {{0.0, p.age, -1}};
  const auto big = integrate_drift(p, IntegratorSettings{}, {p.age});
  EXPECT_NEAR(big.final_speed / p.heating.dispersion_at(p.age), 1.0, 0.02);
  auto small = single_phase(kOumuamua, {"cloud", 1e12, 3e-9, 1e3, 1.0}, DriftEffects::all(), p.age);
  EXPECT_LT(integrate_drift(small, IntegratorSettings{}, {p.age}).final_speed,
            0.2 * p.heating.dispersion_at(p.age));
}

TEST(DriftIntegrator, BadInputsAreClearErrors) {
  const IsmPhase p{"x", 1e6, 1e-9, 1e3, 1.0};
  auto expect_error = [](DriftProblem pb, const std::string& word) {
    try {
      integrate_drift(pb, IntegratorSettings{}, {});
      FAIL() << "accepted, expected an error about " << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  expect_error(single_phase({100.0, -10.0, 1000.0}, p, {}, c::Gyr), "c > 0");
  expect_error(single_phase({5.0, 10.0, 1000.0}, p, {}, c::Gyr), "a >= c");
  auto zero_age = single_phase(kOumuamua, p, {}, c::Gyr);
  zero_age.age = 0.0;
  expect_error(zero_age, "age");
  IntegratorSettings bad;
  bad.stepper = "euler";
  EXPECT_THROW(integrate_drift(single_phase(kOumuamua, p, {}, c::Gyr), bad, {}), std::invalid_argument);
}
