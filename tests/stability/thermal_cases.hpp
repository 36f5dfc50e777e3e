#pragma once
// The Figure 3a thermal run with every knob the stability cases turn, and the checks
// they share (tests/stability/test_stability_thermal*.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "tests/thermal/figure3a_case.hpp"
#include "thermal/thermal_run.hpp"

namespace tidalfrag::thermal::stability {

inline constexpr double day = constants::day;

// The Figure 3a set-up (0.5 M_sun, parabolic, d_p 3.5e8 m, -153,000 d .. +110,000 d).
using Case = test_cases::Figure3aCase;
inline RunResult run_case(const Case& c) { return test_cases::run_figure3a_case(c); }

// No NaN anywhere, and the ledger closes: |E_surface / (H(t_end) - H(t_0)) - 1| < tol.
inline void expect_stable(const RunResult& r, double balance_tolerance = 1e-6) {
  for (double T : r.final_profile) ASSERT_TRUE(std::isfinite(T) && T > 0.0);
  for (double T : r.surface_temperature) ASSERT_TRUE(std::isfinite(T) && T > 0.0);
  for (double z : r.deepest_front_depth) ASSERT_TRUE(std::isfinite(z));
  ASSERT_TRUE(std::isfinite(r.peak_surface_temperature));
  ASSERT_GT(r.stored_heat_change, 0.0);
  EXPECT_NEAR(r.net_surface_energy / r.stored_heat_change, 1.0, balance_tolerance);
}

// Radiative equilibrium of the paper's surface (A 0.01, eps 0.95) at distance d.
inline double equilibrium_temperature(double star_mass, double d) {
  const double F = constants::main_sequence_flux_1AU(star_mass) * std::pow(constants::AU / d, 2);
  return std::pow(0.99 * F / (0.95 * constants::sigma_SB), 0.25);
}

inline const RunResult& reference_3a() {
  static const RunResult r = run_case(Case{});
  return r;
}

}  // namespace tidalfrag::thermal::stability
