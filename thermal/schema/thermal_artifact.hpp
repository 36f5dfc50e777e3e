#pragma once
// The contract of thermal.h5 (schema tidalfrag.thermal), written by the thermal stage
// (thermal/thermal_output.cpp) and read by the outgassing stage and the pipeline
// (docs/artifacts.md). One group per run, formation/run_NNN and passage/run_NNN; the
// dataset names below are inside a run's group. Header-only, core only.
#include <string>
#include <vector>

#include "core/schema.hpp"

namespace tidalfrag::thermal_artifact {

inline constexpr const char* kFormation = "formation";
inline constexpr const char* kPassage = "passage";

// In every run's group: the species and their fronts.
inline const DatasetSpec time{"time", "s", "output times since periastron"};
inline const DatasetSpec species_names{"species_names", "1", "species, in the column order of front_depth"};
inline const DatasetSpec species_temperature{"species_temperature", "K", "sublimation (melting) temperature"};
inline const DatasetSpec deepest_front_depth{
    "deepest_front_depth", "m", "deepest depth ever at or above the species temperature; ice below survives"};
inline const DatasetSpec peak_surface_temperature{"peak_surface_temperature", "K",
                                                  "highest surface temperature of the run"};
inline const DatasetSpec peak_surface_time{"peak_surface_time", "s", "since periastron"};
inline const DatasetSpec surface_temperature{"surface_temperature", "K", "T at z = 0"};
inline const DatasetSpec depths{"depths", "m", "depths of the temperature columns"};
inline const DatasetSpec temperature{"temperature", "K", "T(t, depth): n_time x n_depth"};
inline const DatasetSpec front_depth{"front_depth", "m", "deepest z with T >= species temperature: n_time x n_species"};
// Passage runs only.
inline const DatasetSpec observation_span{"observation_span", "s", "since perihelion"};
inline const DatasetSpec observation_front_depth{"observation_front_depth", "m",
                                                 "deepest front depth reached by the end of the observation span"};
inline const DatasetSpec observation_start_front_depth{
    "observation_start_front_depth", "m",
    "deepest front depth reached by the start of the observation span (ice above it "
    "sublimated before the observations)"};
// The cells of the depth grid, profiles, crossings and the energy balance.
inline const DatasetSpec grid_centre{"grid/centre", "m", "cell centres"};
inline const DatasetSpec grid_width{"grid/width", "m", "cell widths"};
inline const DatasetSpec max_temperature{"max_temperature", "K", "highest T ever per cell"};
inline const DatasetSpec final_temperature{"final_temperature", "K", "T per cell at end_time"};
inline const DatasetSpec profile_time{"profiles/time", "s", "times of the full profiles"};
inline const DatasetSpec profile_temperature{"profiles/temperature", "K", "T per cell: n_profile x n_cell"};
inline const DatasetSpec crossing_time{"crossings/time", "s", "root-located times T(depth) = species temperature"};
inline const DatasetSpec crossing_depth_index{"crossings/depth_index", "1", "index into depths"};
inline const DatasetSpec crossing_species_index{"crossings/species_index", "1", "index into species_names"};
inline const DatasetSpec crossing_direction{"crossings/direction", "1", "+1 warming through, -1 cooling through"};
inline const DatasetSpec net_surface_energy{"energy/net_surface_energy", "J/m^2",
                                            "time integral of absorbed - emitted - latent flux"};
inline const DatasetSpec stored_heat_change{"energy/stored_heat_change", "J/m^2",
                                            "change in column heat content; equals net_surface_energy - latent_energy"};
inline const DatasetSpec latent_energy{"energy/latent_energy", "J/m^2",
                                       "heat taken by the receding ice tables, sum of L M (0 without ice_retreat)"};
// CVODE's statistics, one element each.
inline const DatasetSpec solver_steps{"solver/steps", "1", "CVODE steps"};
inline const DatasetSpec solver_rhs_evaluations{"solver/rhs_evaluations", "1", "CVODE right-hand-side evaluations"};
inline const DatasetSpec solver_jacobian_evaluations{"solver/jacobian_evaluations", "1", "CVODE Jacobian evaluations"};
inline const DatasetSpec solver_root_evaluations{"solver/root_evaluations", "1",
                                                 "CVODE root-function evaluations (front crossings)"};
inline const DatasetSpec solver_error_test_failures{"solver/error_test_failures", "1",
                                                    "CVODE local error test failures"};
inline const DatasetSpec solver_wall_time{"solver/wall_time", "s", "time inside CVODE"};
inline const DatasetSpec solver_cells{"solver/cells", "1", "cells of the depth grid"};
// Effect ice_retreat, inside a run's group (rows: output times, columns: ice species).
inline const DatasetSpec ice_species_names{"ice/species_names", "1", "ice species, in the column order of the ice/ tables"};
inline const DatasetSpec ice_table_depth{"ice/table_depth", "m", "depth of the ice table z_i(t): n_time x n_ice"};
inline const DatasetSpec ice_table_temperature{"ice/table_temperature", "K", "temperature at the ice table: n_time x n_ice"};
inline const DatasetSpec ice_flux{"ice/flux", "kg/(m^2 s)",
                                  "vapour mass flux J(t) leaving per unit area of the column: n_time x n_ice"};
inline const DatasetSpec ice_lost{"ice/lost", "kg/m^2", "ice lost per unit area since the run's start: n_time x n_ice"};
inline const DatasetSpec ice_remaining{"ice/remaining", "kg/m^2",
                                       "ice left per unit area, below the table down to the column bottom: n_time x n_ice"};
inline const DatasetSpec ice_density{"ice/ice_density", "kg/m^3", "ice mass per bulk volume below the table (f rho)"};
inline const DatasetSpec ice_initial_table_depth{"ice/initial_table_depth", "m", "depth of each ice table at the run's start"};
namespace attr {
// The root: the column's material and illumination, shared by every run.
inline const AttributeSpec albedo{"albedo", "1", "Bond albedo A"};
inline const AttributeSpec emissivity{"emissivity", "1", "thermal emissivity epsilon"};
inline const AttributeSpec conductivity{"conductivity", "W/(m K)", "thermal conductivity k0 (with conductivity_T, k(T) = k0 (1 + chi (T/T_ref)^3))"};
inline const AttributeSpec density{"density", "kg/m^3", "bulk density rho"};
inline const AttributeSpec heat_capacity{"heat_capacity", "J/(kg K)", "specific heat capacity c"};
inline const AttributeSpec illumination{"illumination", "1",
                                        "mu0, the illumination factor (already includes the 1/4 of rotation.mode: average)"};
inline const AttributeSpec mean_illumination{
    "mean_illumination", "1",
    "time-mean mu of the surface: mu0, or mu0/pi for the spinning equatorial element of rotation.mode: spin"};
inline const AttributeSpec column_depth{"column_depth", "m", "depth of the column's bottom"};
// A run's group (formation/run_NNN, passage/run_NNN).
inline const AttributeSpec fragment_index{"fragment_index", "1", "the dem.h5 fragment row the run heats; -1: the scene's body"};
inline const AttributeSpec run_start_time{"start_time", "s", "time since periastron (perihelion for a passage run) the run starts at"};
inline const AttributeSpec run_end_time{"end_time", "s", "time since periastron (perihelion for a passage run) the run ends at"};
inline const AttributeSpec initial_temperature{"initial_temperature", "K", "temperature of the column at the run's start"};
}  // namespace attr

inline const std::vector<AttributeSpec>& attributes() {
  static const std::vector<AttributeSpec> list = {attr::albedo,        attr::emissivity,   attr::conductivity,
                                                  attr::density,       attr::heat_capacity, attr::illumination,
                                                  attr::mean_illumination, attr::column_depth};
  return list;
}
inline const std::vector<AttributeSpec>& run_attributes() {
  static const std::vector<AttributeSpec> list = {attr::fragment_index, attr::run_start_time, attr::run_end_time,
                                                  attr::initial_temperature};
  return list;
}

// The path of a run's dataset: "formation/run_000/deepest_front_depth".
inline std::string in_run(const std::string& run_group, const DatasetSpec& d) { return run_group + "/" + d.name; }

// Every dataset of a run's group, for the reference's test (docs/artifacts.md).
inline const std::vector<DatasetSpec>& datasets() {
  static const std::vector<DatasetSpec> all = {
      time, species_names, species_temperature, deepest_front_depth, peak_surface_temperature, peak_surface_time,
      surface_temperature, depths, temperature, front_depth, observation_span, observation_front_depth,
      observation_start_front_depth, grid_centre, grid_width, max_temperature, final_temperature, profile_time,
      profile_temperature, crossing_time, crossing_depth_index, crossing_species_index, crossing_direction,
      net_surface_energy, stored_heat_change, latent_energy, solver_steps, solver_rhs_evaluations,
      solver_jacobian_evaluations, solver_root_evaluations, solver_error_test_failures, solver_wall_time,
      solver_cells, ice_species_names, ice_table_depth, ice_table_temperature, ice_flux, ice_lost, ice_remaining,
      ice_density, ice_initial_table_depth};
  return all;
}

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.thermal", 1, {}, {}, {}};
  return s;
}

}  // namespace tidalfrag::thermal_artifact
