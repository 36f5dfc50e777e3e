#pragma once
// The outgassing check for one body: production rate needed for 'Oumuamua's
// non-gravitational acceleration versus the sublimation-limited maximum, at 1 AU
// and along the observed span, and the ice inventory versus the mass needed
// (paper, Methods "Vaporising H2O ice"; docs/model.md section 10).
#include <limits>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "dynamics/outgassing_physics.hpp"
#include "core/choice.hpp"

namespace tidalfrag::dynamics {

// Which area an estimate uses: pi a b (the paper's A_eff), a quarter of the surface
// (orientation average of a tumbling body), the whole surface (every facet of a
// tumbling body is heated at some time), or, for the inventory only, the area matched
// to the thermal column's illumination: the rate's cross-section over the column's
// time-mean mu, at most the surface (see matched_inventory_area).
enum class AreaChoice { projected, orientation_averaged, surface, matched };

// Which ice layer the inventory counts, between isotherm depths z_f (the deepest depth at
// T_sub): since_formation, [z_dry, z_f(end)], the paper's reading (ice below the formation
// dry depth that the 2017 passage heats to T_sub by the span's end; the default), or
// in_span, [max(z_dry, z_f(start)), z_f(end)], a lower bound whose premise, that the ice
// above the span-start isotherm had already sublimated, an isotherm does not establish:
// the heat conducted to those depths before the span sublimates a few per cent of it
// (docs/scene_dynamics.md). Effect ice_retreat of the thermal stage computes where the ice is.
enum class InventoryLayer { in_span, since_formation };

// A column heated with time-mean illumination mu_bar absorbs mu_bar F per unit area;
// a body presenting the cross-section A_cross to the Sun absorbs A_cross F, so the
// column's depths hold over A_cross / mu_bar: pi a b for the paper's permanently
// sub-solar column (mu_bar = 1), the whole surface for the fast-rotator average
// (mu_bar = 1/4). Never more than the surface S.
double matched_inventory_area(double cross_section, double mean_illumination, double surface_area);

// One inventory estimate: a layer over an area.
struct InventoryEstimate {
  InventoryLayer layer = InventoryLayer::since_formation;
  AreaChoice area = AreaChoice::matched;
  double top = 0.0, bottom = 0.0;  // m, the layer counted
  double area_m2 = 0.0;            // m^2
  double mass = 0.0;               // kg of ice
  double margin = 0.0;             // mass / required mass over the span
  bool sufficient = false;
};

struct ObservationSpan {
  double gravitational_parameter = 1.32712440018e20;  // G M_sun, m^3/s^2
  double perihelion_distance = 0.2559116 * constants::AU;  // m
  double eccentricity = 1.201134;
  double start = 39.5 * constants::day;  // s since perihelion (2017-10-19)
  double end = 114.5 * constants::day;   // s (2018-01-02)
  int samples = 151;
};

struct OutgassingInputs {
  double a = 100.0, b = 10.0, c = 10.0;  // semi-axes, m, a >= b >= c
  double density = 1000.0;               // kg/m^3
  SublimationParameters sublimation;
  ThrustModel thrust;
  ObservationSpan span;
  double dry_depth = 0.0;      // m, depth left dry at formation (thermal 3a/3b)
  double reached_depth = 0.0;  // m, deepest front by the end of the span (thermal 3c)
  // m, deepest front by the start of the span (thermal 3c); NaN: unknown, then only the
  // since_formation layer can be counted.
  double span_start_depth = std::numeric_limits<double>::quiet_NaN();
  double mean_illumination = 1.0;  // time-mean mu of the thermal column (1: sub-solar)
  double ice_mass_fraction = 0.5;
  AreaChoice rate_area = AreaChoice::projected;
  InventoryLayer inventory_layer = InventoryLayer::since_formation;
  AreaChoice inventory_area = AreaChoice::matched;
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
  double matched_area = 0.0;                    // m^2, matched_inventory_area
  double inventory = 0.0;                       // kg, the chosen layer over inventory_area
  double inventory_margin = 0.0;                // inventory / required_mass_span
  double inventory_top = 0.0, inventory_bottom = 0.0;  // m, the chosen layer
  double inventory_area_m2 = 0.0;               // m^2, the chosen area
  double break_even_ice_fraction = 0.0;         // ice fraction giving margin 1
  // The paper's count, kept for comparison: [z_dry, z_f(end)] over the whole surface.
  InventoryEstimate since_formation_surface;
  // The chosen estimate and its neighbours with one choice changed (layer, area): the
  // verdict names the choice that flips it. Entry 0 is the chosen one.
  std::vector<InventoryEstimate> inventory_choices;
  std::string deciding_choice;                  // "layer", "area", "layer and area", "both together", "none"
  double required_mass_fraction = 0.0;          // required_mass_span / mass
  std::vector<double> time, distance, required_rate, maximum_rate;  // along the span
  bool rate_sufficient = false;
  bool inventory_sufficient = false;
  std::string verdict;  // one line with the deciding numbers
};

OutgassingResult check_outgassing(const OutgassingInputs& in);

}  // namespace tidalfrag::dynamics

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dynamics::AreaChoice> {
  using A = dynamics::AreaChoice;
  static constexpr std::pair<A, const char*> entries[] = {{A::projected, "projected"},
                                                          {A::orientation_averaged, "orientation_averaged"},
                                                          {A::surface, "surface"},
                                                          {A::matched, "matched"}};
};

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dynamics::InventoryLayer> {
  using L = dynamics::InventoryLayer;
  static constexpr std::pair<L, const char*> entries[] = {{L::in_span, "in_span"},
                                                          {L::since_formation, "since_formation"}};
};
