#pragma once
// The Figure 3a thermal flyby with every knob the hard-case and stability tests turn
// (tests/thermal/test_thermal_hard_cases.cpp, tests/stability/test_stability_thermal*.cpp).
#include "core/constants.hpp"
#include "core/kepler.hpp"
#include "thermal/thermal_run.hpp"

namespace tidalfrag::thermal::test_cases {

// 0.5 M_sun, parabolic, d_p 3.5e8 m, -153,000 d .. +110,000 d, the default grid.
struct Figure3aCase {
  double star_mass = 0.5 * constants::M_sun;
  double periastron = 3.5e8;
  double eccentricity = 1.0;
  double start = -153000 * constants::day, end = 110000 * constants::day;
  double first_cell = 1e-5, growth = 1.05, depth = 20.0;
  double rtol = 1e-6;
  double atol = 0.0;  // K; 0 = the same number as rtol
  ThermalMaterial material{};
  HeatColumnOptions options{};
};

inline RunResult run_figure3a_case(const Figure3aCase& c) {
  const KeplerOrbit orbit(constants::G * c.star_mass, c.periastron, c.eccentricity);
  const StellarOrbitFlux flux(orbit, constants::main_sequence_flux_1AU(c.star_mass));
  DepthGridSpec gs;
  gs.depth = c.depth;
  gs.first_cell = c.first_cell;
  gs.growth = c.growth;
  const HeatColumn column(make_depth_grid(gs), c.material, flux, c.options);
  RunSpec s;
  s.start_time = c.start;
  s.end_time = c.end;
  s.initial_temperature = 10.0;
  s.output_times = {c.start, 0.0, c.end};
  s.probe_depths = {0.01, 0.1, 0.2, 0.5, 1.0};
  s.species = paper_species();
  s.breakpoints = {0.0};
  s.rtol = c.rtol;
  s.atol = c.atol > 0.0 ? c.atol : c.rtol;
  return run_thermal(column, s);
}

}  // namespace tidalfrag::thermal::test_cases
