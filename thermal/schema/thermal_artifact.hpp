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
// Attribute of a run's group: the dem.h5 fragment row it heats (-1: the scene's body).
inline constexpr const char* kFragmentIndexAttribute = "fragment_index";
// Root attribute: the mean illumination factor of the runs' surface.
inline constexpr const char* kMeanIlluminationAttribute = "mean_illumination";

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
