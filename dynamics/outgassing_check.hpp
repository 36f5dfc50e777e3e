#pragma once
// The outgassing check for one body: production rate needed for 'Oumuamua's
// non-gravitational acceleration versus the sublimation-limited maximum, at 1 AU
// and along the observed span, and the ice inventory versus the mass needed
// (paper, Methods "Vaporising H2O ice"; SPEC.md section 6).
#include <string>
#include <vector>

#include "dynamics/outgassing_physics.hpp"

namespace tidalfrag::dynamics {

// Which area an estimate uses: pi a b (the paper's A_eff), a quarter of the surface
// (orientation average of a tumbling body), or the whole surface (every facet of a
// tumbling body is heated at some time; for the inventory).
enum class AreaChoice { projected, orientation_averaged, surface };
AreaChoice area_choice_from_string(const std::string& name);
std::string to_string(AreaChoice choice);

struct ObservationSpan {
  double gravitational_parameter = 1.32712440018e20;  // G M_sun, m^3/s^2
  double perihelion_distance = 0.2559116 * 1.495978707e11;  // m
  double eccentricity = 1.201134;
  double start = 39.5 * 86400.0;  // s since perihelion (2017-10-19)
  double end = 114.5 * 86400.0;   // s (2018-01-02)
  int samples = 151;
};

struct OutgassingInputs {
  double a = 100.0, b = 10.0, c = 10.0;  // semi-axes, m, a >= b >= c
  double density = 1000.0;               // kg/m^3
  SublimationParameters sublimation;
  ThrustModel thrust;
  ObservationSpan span;
  double dry_depth = 0.0;      // m, depth left dry at formation (thermal 3a/3b)
  double reached_depth = 0.0;  // m, depth at T_sub by the end of the span (thermal 3c)
  double ice_mass_fraction = 0.5;
  AreaChoice rate_area = AreaChoice::projected;
  AreaChoice inventory_area = AreaChoice::surface;
};

struct OutgassingResult {
  double mass = 0.0;  // 4/3 pi a b c rho
  double projected_area = 0.0, averaged_area = 0.0, surface_area = 0.0;  // m^2
  double required_rate_1AU = 0.0;               // kg/s
  double maximum_rate_1AU_projected = 0.0;      // kg/s, A_eff = pi a b
  double maximum_rate_1AU_averaged = 0.0;       // kg/s, A_eff = S/4
  double rate_margin_1AU = 0.0;                 // Q_max/Q_req with rate_area
  double minimum_rate_margin_span = 0.0;        // smallest Q_max/Q_req over the span
  double required_mass_span = 0.0;              // kg, integral of Q_req over the span
  double inventory = 0.0;                       // kg, with inventory_area
  double inventory_margin = 0.0;                // inventory / required_mass_span
  double break_even_ice_fraction = 0.0;         // ice fraction giving margin 1
  double required_mass_fraction = 0.0;          // required_mass_span / mass
  std::vector<double> time, distance, required_rate, maximum_rate;  // along the span
  bool rate_sufficient = false;
  bool inventory_sufficient = false;
  std::string verdict;  // one line with the deciding numbers
};

OutgassingResult check_outgassing(const OutgassingInputs& in);

}  // namespace tidalfrag::dynamics
