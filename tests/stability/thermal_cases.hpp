#pragma once
// The Figure 3a thermal run with every knob the stability cases turn, and the checks
// they share (tests/stability/test_stability_thermal*.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "thermal/thermal_run.hpp"

namespace tidalfrag::thermal::stability {

inline constexpr double day = constants::day;

// The Figure 3a set-up (0.5 M_sun, parabolic, d_p 3.5e8 m, -153,000 d .. +110,000 d).
struct Case {
  double star_mass = 0.5 * constants::M_sun;
  double periastron = 3.5e8;
  double eccentricity = 1.0;
  double start = -153000 * day, end = 110000 * day;
  double conductivity = 1e-3;
  double first_cell = 1e-5, growth = 1.05, depth = 20.0;
  double rtol = 1e-6, atol = 1e-6;
};

inline RunResult run_case(const Case& c) {
  const KeplerOrbit orbit(constants::G * c.star_mass, c.periastron, c.eccentricity);
  const StellarOrbitFlux flux(orbit, constants::main_sequence_flux_1AU(c.star_mass));
  DepthGridSpec gs;
  gs.depth = c.depth;
  gs.first_cell = c.first_cell;
  gs.growth = c.growth;
  ThermalMaterial material;
  material.conductivity = c.conductivity;
  const HeatColumn column(make_depth_grid(gs), material, flux);
  RunSpec s;
  s.start_time = c.start;
  s.end_time = c.end;
  s.initial_temperature = 10.0;
  s.output_times = {c.start, 0.0, c.end};
  s.probe_depths = {0.01, 0.1, 0.2, 0.5, 1.0};
  s.species = paper_species();
  s.breakpoints = {0.0};
  s.rtol = c.rtol;
  s.atol = c.atol;
  return run_thermal(column, s);
}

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
