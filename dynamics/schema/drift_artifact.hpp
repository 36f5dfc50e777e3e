#pragma once
// The contracts of drift.h5 (schema tidalfrag.drift) and outgassing.h5 (schema
// tidalfrag.outgassing), written by the drift and outgassing stages
// (dynamics/drift_stage.cpp, dynamics/outgassing_stage.cpp) and read by the pipeline
// (docs/artifacts.md). Every dataset either file holds is named here once; datasets()
// lists them for the reference's test. Header-only, core only.
#include <vector>

#include "core/schema.hpp"

// The body columns drift.h5 and outgassing.h5 share, one row per body.
namespace tidalfrag::body_columns {

inline const DatasetSpec fragment_index{"bodies/fragment_index", "1", "row in dem.h5 fragments/, -1: scene body"};
inline const DatasetSpec a{"bodies/a", "m", "longest semi-axis"};
inline const DatasetSpec b{"bodies/b", "m", "intermediate semi-axis"};
inline const DatasetSpec c{"bodies/c", "m", "shortest semi-axis"};
inline const DatasetSpec density{"bodies/density", "kg/m^3", "bulk density"};

inline const std::vector<DatasetSpec>& datasets() {
  static const std::vector<DatasetSpec> all = {fragment_index, a, b, c, density};
  return all;
}

}  // namespace tidalfrag::body_columns

namespace tidalfrag::drift_artifact {

// Scalars: the settings of the run.
inline const DatasetSpec age{"age", "s", "time integrated since ejection"};
inline const DatasetSpec stellar_dispersion_speed{"stellar_dispersion_speed", "m/s", "v_d0"};
inline const DatasetSpec heating_time{"heating_time", "s", "tau_d0"};
inline const DatasetSpec stellar_dispersion_at_age{"stellar_dispersion_at_age", "m/s",
                                                   "v_d(age) = v_d0 (age/tau_d0)^(1/2)"};
inline const DatasetSpec terminal_tolerance{"terminal_tolerance", "1",
                                            "band |v/v_term - 1| that defines reaching terminal speed"};

// The ISM phases, one row per phase.
inline const DatasetSpec phase_name{"phases/name", "1", "ISM phase names"};
inline const DatasetSpec phase_number_density{"phases/number_density", "m^-3", "hydrogen number density of each phase"};
inline const DatasetSpec phase_magnetic_field{"phases/magnetic_field", "T", "magnetic field strength of each phase"};
inline const DatasetSpec phase_alfven_speed{"phases/alfven_speed", "m/s", "Alfven speed of each phase"};
inline const DatasetSpec phase_residence_fraction{"phases/residence_fraction", "1",
                                                  "fraction of the time spent in each phase"};

// The first body's ISM history, one row per segment (realised_fraction: per phase).
inline const DatasetSpec history_start{"history/start", "s", "segments of the first body's ISM history"};
inline const DatasetSpec history_end{"history/end", "s", "end of each segment, since ejection"};
inline const DatasetSpec history_phase{"history/phase", "1", "index into phases/, -1: averaged medium"};
inline const DatasetSpec history_realised_fraction{"history/realised_fraction", "1",
                                                   "fraction of the history each phase actually took"};

// The bodies, one row per body (besides body_columns).
inline const DatasetSpec time{"time", "s", "output times since ejection"};
inline const DatasetSpec speed{"bodies/speed", "m/s", "speed relative to the LSR, n_bodies x n_time"};
inline const DatasetSpec drift_mass{"bodies/drift_mass", "kg", "pi rho a c^2 (the paper's normalisation)"};
inline const DatasetSpec initial_speed{"bodies/initial_speed", "m/s", "speed relative to the LSR at ejection"};
inline const DatasetSpec final_speed{"bodies/final_speed", "m/s", "speed relative to the LSR at the age"};
inline const DatasetSpec terminal_speed{"bodies/terminal_speed", "m/s",
                                        "combined terminal speed of the residence-averaged medium, active effects"};
inline const DatasetSpec time_to_terminal{"bodies/time_to_terminal", "s",
                                          "time after which |v/v_term - 1| stays within terminal_tolerance; NaN if never"};
inline const DatasetSpec terminal_speed_gas_drag{"bodies/terminal_speed_gas_drag", "m/s",
                                                 "closed form, averaged medium"};
inline const DatasetSpec terminal_speed_alfven{"bodies/terminal_speed_alfven", "m/s", "closed form, averaged medium"};
inline const DatasetSpec terminal_speed_gas_drag_by_phase{
    "bodies/terminal_speed_gas_drag_by_phase", "m/s",
    "closed-form gas-drag terminal speed in each phase, n_bodies x n_phases"};
inline const DatasetSpec terminal_speed_alfven_by_phase{
    "bodies/terminal_speed_alfven_by_phase", "m/s",
    "closed-form Alfven-wing terminal speed in each phase, n_bodies x n_phases"};
inline const DatasetSpec spin_period{"bodies/spin_period", "s", "spin period used for the spin-down times"};
inline const DatasetSpec harris_damping_time{"bodies/harris_damping_time", "s", "Harris (1994) tumbling damping"};
inline const DatasetSpec alfven_spin_down_time{"bodies/alfven_spin_down_time", "s",
                                               "residence-weighted Alfven-wing spin-down time tau_omega"};
inline const DatasetSpec alfven_spin_down_time_by_phase{"bodies/alfven_spin_down_time_by_phase", "s",
                                                        "Alfven-wing spin-down time in each phase, n_bodies x n_phases"};

// The population run (drift.population), one row per drawn body or per c bin.
inline const DatasetSpec population_c{"population/c", "m", "shortest semi-axis of each drawn body"};
inline const DatasetSpec population_a{"population/a", "m", "longest semi-axis of each drawn body"};
inline const DatasetSpec population_final_speed{"population/final_speed", "m/s", "speed relative to the LSR at the age"};
inline const DatasetSpec population_terminal_speed{"population/terminal_speed", "m/s",
                                                   "combined terminal speed of the averaged medium"};
inline const DatasetSpec population_bin_edges{"population/bin_edges", "m", "logarithmic bins in c"};
inline const DatasetSpec population_bin_median_speed{"population/bin_median_speed", "m/s",
                                                     "median final speed in each c bin"};
inline const DatasetSpec population_bin_p16_speed{"population/bin_p16_speed", "m/s",
                                                  "16th percentile of the final speed in each c bin"};
inline const DatasetSpec population_bin_p84_speed{"population/bin_p84_speed", "m/s",
                                                  "84th percentile of the final speed in each c bin"};
inline const DatasetSpec population_bin_count{"population/bin_count", "1", "bodies in each c bin"};
inline const DatasetSpec population_bin_fraction_below_reference{"population/bin_fraction_below_reference", "1",
                                                                 "fraction of each bin slower than reference_speed"};
inline const DatasetSpec population_age{"population/age", "s", "time integrated since ejection"};
inline const DatasetSpec population_stellar_dispersion_at_age{"population/stellar_dispersion_at_age", "m/s",
                                                              "v_d(age) = v_d0 (age/tau_d0)^(1/2)"};
inline const DatasetSpec population_reference_speed{"population/reference_speed", "m/s",
                                                    "'Oumuamua's speed relative to the LSR"};

namespace attr {
inline const AttributeSpec effects{"effects", "", "the active effects, comma-separated (drift.effects)"};
inline const AttributeSpec ism_history{"ism_history", "",
                                       "drift.ism.history: averaged (the residence-weighted mean medium), cyclic or random phases"};
inline const AttributeSpec body_source{"body_source", "", "scene: the scene's body; dem: the selected dem fragments"};
inline const AttributeSpec stepper{"stepper", "", "the GSL odeiv2 stepper (drift.integrator.stepper)"};
inline const AttributeSpec integrator_steps{"integrator_steps", "1", "steps the integrator took over every body"};
}  // namespace attr

inline const std::vector<AttributeSpec>& attributes() {
  static const std::vector<AttributeSpec> list = {attr::effects, attr::ism_history, attr::body_source, attr::stepper,
                                                  attr::integrator_steps};
  return list;
}

inline const std::vector<DatasetSpec>& datasets() {
  static const std::vector<DatasetSpec> all = [] {
    std::vector<DatasetSpec> list = {age, stellar_dispersion_speed, heating_time, stellar_dispersion_at_age,
                                     terminal_tolerance, phase_name, phase_number_density, phase_magnetic_field,
                                     phase_alfven_speed, phase_residence_fraction, history_start, history_end,
                                     history_phase, history_realised_fraction, time, speed};
    list.insert(list.end(), body_columns::datasets().begin(), body_columns::datasets().end());
    for (const DatasetSpec& d :
         {drift_mass, initial_speed, final_speed, terminal_speed, time_to_terminal, terminal_speed_gas_drag,
          terminal_speed_alfven, terminal_speed_gas_drag_by_phase, terminal_speed_alfven_by_phase, spin_period,
          harris_damping_time, alfven_spin_down_time, alfven_spin_down_time_by_phase, population_c, population_a,
          population_final_speed, population_terminal_speed, population_bin_edges, population_bin_median_speed,
          population_bin_p16_speed, population_bin_p84_speed, population_bin_count,
          population_bin_fraction_below_reference, population_age, population_stellar_dispersion_at_age,
          population_reference_speed})
      list.push_back(d);
    return list;
  }();
  return all;
}

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.drift", 1, {time, speed}, {}, {}};
  return s;
}

}  // namespace tidalfrag::drift_artifact

namespace tidalfrag::outgassing_artifact {

// Scalars: the depths and fractions the verdicts were taken with.
inline const DatasetSpec span_start_depth{"span_start_depth", "m",
                                          "depth at T_sub by the start of the observation span (NaN: unknown)"};
inline const DatasetSpec mean_illumination{"mean_illumination", "1",
                                           "time-mean mu of the thermal column the depths come from"};
inline const DatasetSpec ice_mass_fraction{"ice_mass_fraction", "1", "mass fraction of H2O ice below the dry layer"};
inline const DatasetSpec reached_depth{"reached_depth", "m", "depth at T_sub by the end of the observation span"};
inline const DatasetSpec observed_mass_loss{"observed_mass_loss", "kg",
                                            "the paper's estimate of H2O lost over the span (reference)"};

// The observation span: its samples, and per body the rates along it (n_bodies x n_time).
inline const DatasetSpec span_time{"span/time", "s", "since perihelion"};
inline const DatasetSpec span_distance{"span/distance", "m", "heliocentric distance"};
inline const DatasetSpec span_required_rate{"span/required_rate", "kg/s", "Q_req(t), n_bodies x n_time"};
inline const DatasetSpec span_maximum_rate{"span/maximum_rate", "kg/s", "Q_max(t) with the rate area"};

// The bodies, one row per body (besides body_columns).
inline const DatasetSpec mass{"bodies/mass", "kg", "4/3 pi a b c rho"};
inline const DatasetSpec projected_area{"bodies/projected_area", "m^2", "pi a b"};
inline const DatasetSpec orientation_averaged_area{"bodies/orientation_averaged_area", "m^2", "surface area / 4"};
inline const DatasetSpec surface_area{"bodies/surface_area", "m^2", "exact ellipsoid surface"};
inline const DatasetSpec required_rate_1AU{"bodies/required_rate_1AU", "kg/s", "Q_req = m a_ng / (eta v_th)"};
inline const DatasetSpec maximum_rate_1AU_projected{"bodies/maximum_rate_1AU_projected", "kg/s",
                                                    "Q_max with A_eff = pi a b"};
inline const DatasetSpec maximum_rate_1AU_averaged{"bodies/maximum_rate_1AU_averaged", "kg/s",
                                                   "Q_max with A_eff = S/4"};
inline const DatasetSpec rate_margin_1AU{"bodies/rate_margin_1AU", "1", "Q_max/Q_req at 1 AU, rate area"};
inline const DatasetSpec minimum_rate_margin_span{"bodies/minimum_rate_margin_span", "1",
                                                  "min Q_max/Q_req over the span"};
inline const DatasetSpec required_mass_span{"bodies/required_mass_span", "kg", "integral of Q_req over the span"};
inline const DatasetSpec required_mass_fraction{"bodies/required_mass_fraction", "1", "required_mass_span / mass"};
inline const DatasetSpec dry_depth{"bodies/dry_depth", "m", "depth left dry at formation"};
inline const DatasetSpec inventory{"bodies/inventory", "kg",
                                   "ice in the chosen layer (inventory_layer) over the chosen area (inventory_area)"};
inline const DatasetSpec inventory_margin{"bodies/inventory_margin", "1", "inventory / required_mass_span"};
inline const DatasetSpec inventory_layer_top{
    "bodies/inventory_layer_top", "m",
    "top of the layer counted: max(dry_depth, span_start_depth) in_span, dry_depth since_formation"};
inline const DatasetSpec inventory_layer_bottom{"bodies/inventory_layer_bottom", "m",
                                                "bottom of the layer counted: reached_depth"};
inline const DatasetSpec inventory_area{"bodies/inventory_area", "m^2", "area the layer is counted over"};
inline const DatasetSpec matched_area{"bodies/matched_area", "m^2",
                                      "rate cross-section / mean_illumination, at most the surface"};
inline const DatasetSpec inventory_since_formation_surface{
    "bodies/inventory_since_formation_surface", "kg",
    "the paper's count: ice between dry_depth and reached_depth over the whole surface"};
inline const DatasetSpec inventory_margin_since_formation_surface{"bodies/inventory_margin_since_formation_surface",
                                                                  "1", "the paper's count / required_mass_span"};
inline const DatasetSpec inventory_deciding_choice{
    "bodies/inventory_deciding_choice", "1",
    "which choice flips the inventory verdict: layer, area, layer and area, both together, none"};
inline const DatasetSpec break_even_ice_fraction{"bodies/break_even_ice_fraction", "1", "ice fraction for margin 1"};
inline const DatasetSpec rate_sufficient{"bodies/rate_sufficient", "1", "1: Q_max >= Q_req over the whole span"};
inline const DatasetSpec inventory_sufficient{"bodies/inventory_sufficient", "1",
                                              "1: inventory >= required_mass_span"};
inline const DatasetSpec verdict{"bodies/verdict", "1", "verdict with the numbers that decided it"};

// The thermal model's own production (thermal effect ice_retreat), when thermal.h5 has it.
inline const DatasetSpec span_model_rate{
    "span/model_rate", "kg/s",
    "Q(t) = J(t) x matched_area from the thermal model's receding ice table, n_bodies x n_time"};
inline const DatasetSpec model_minimum_rate_margin{"bodies/model_minimum_rate_margin", "1",
                                                   "min Q/Q_req over the span (ice_retreat)"};
inline const DatasetSpec model_mass_span{"bodies/model_mass_span", "kg", "integral of the model's Q over the span"};
inline const DatasetSpec model_mass_margin{"bodies/model_mass_margin", "1", "model_mass_span / required_mass_span"};
inline const DatasetSpec model_ice_left{"bodies/model_ice_left", "kg",
                                        "ice below the model's table at the span's start, over matched_area"};
inline const DatasetSpec model_sufficient{"bodies/model_sufficient", "1",
                                          "1: the model's Q >= Q_req over the whole span and enough ice is left"};

namespace attr {
// The root: the choices the check ran with and where each input came from.
inline const AttributeSpec species{"species", "", "the ice species checked (H2O)"};
inline const AttributeSpec body_source{"body_source", "", "scene: the scene's body; dem: the selected dem fragments"};
inline const AttributeSpec dry_depth_source{"dry_depth_source", "",
                                            "scene or thermal: where dry_depth (left dry at formation) came from"};
inline const AttributeSpec reached_depth_source{"reached_depth_source", "",
                                                "scene or thermal: where reached_depth came from"};
inline const AttributeSpec rate_area{"rate_area", "",
                                     "the area Q_max is taken over (outgassing.thrust.area): projected, "
                                     "orientation_averaged or surface"};
inline const AttributeSpec inventory_area{"inventory_area", "",
                                          "the area the ice layer is counted over: matched, projected, "
                                          "orientation_averaged or surface"};
inline const AttributeSpec inventory_layer{"inventory_layer", "",
                                           "since_formation: the ice between dry_depth and reached_depth; in_span: "
                                           "only that below span_start_depth (a lower bound)"};
inline const AttributeSpec span_start_depth_source{"span_start_depth_source", "",
                                                   "scene, thermal or none: where span_start_depth came from"};
inline const AttributeSpec mean_illumination_source{"mean_illumination_source", "",
                                                    "scene, thermal or default: where mean_illumination came from"};
inline const AttributeSpec verdict_source{"verdict_source", "",
                                          "ice_retreat: the thermal model's receding ice decided; isotherm: the "
                                          "front-depth inventory decided"};
}  // namespace attr

inline const std::vector<AttributeSpec>& attributes() {
  static const std::vector<AttributeSpec> list = {
      attr::species,         attr::body_source,     attr::dry_depth_source,        attr::reached_depth_source,
      attr::rate_area,       attr::inventory_area,  attr::inventory_layer,         attr::span_start_depth_source,
      attr::mean_illumination_source, attr::verdict_source};
  return list;
}

inline const std::vector<DatasetSpec>& datasets() {
  static const std::vector<DatasetSpec> all = [] {
    std::vector<DatasetSpec> list = {span_start_depth, mean_illumination, ice_mass_fraction, reached_depth,
                                     observed_mass_loss, span_time, span_distance, span_required_rate,
                                     span_maximum_rate};
    list.insert(list.end(), body_columns::datasets().begin(), body_columns::datasets().end());
    for (const DatasetSpec& d :
         {mass, projected_area, orientation_averaged_area, surface_area, required_rate_1AU,
          maximum_rate_1AU_projected, maximum_rate_1AU_averaged, rate_margin_1AU, minimum_rate_margin_span,
          required_mass_span, required_mass_fraction, dry_depth, inventory, inventory_margin, inventory_layer_top,
          inventory_layer_bottom, inventory_area, matched_area, inventory_since_formation_surface,
          inventory_margin_since_formation_surface, inventory_deciding_choice, break_even_ice_fraction,
          rate_sufficient, inventory_sufficient, verdict, span_model_rate, model_minimum_rate_margin,
          model_mass_span, model_mass_margin, model_ice_left, model_sufficient})
      list.push_back(d);
    return list;
  }();
  return all;
}

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.outgassing", 1, {verdict}, {}, {}};
  return s;
}

}  // namespace tidalfrag::outgassing_artifact
