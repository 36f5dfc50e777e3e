#pragma once
// The flyby stage's configuration: the scene's `flyby` section read and checked once
// (keys in docs/scene_flyby.md), with the star and orbit of the scene header.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/scene.hpp"
#include "dem/flyby/flyby_convergence.hpp"
#include "dem/flyby/fragments.hpp"
#include "dem/flyby/initial_spin.hpp"
#include "dem/engine/material.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/engine/simulation.hpp"
#include "dem/flyby/tidal_field.hpp"

namespace tidalfrag::dem {

struct FlybyConfig {
  DemEffects effects;                  // the engine's and the flyby's own (dem/engine/effects.hpp)
  MaterialParameters material;
  SimulationOptions integration;
  std::optional<double> start_time;   // s since periastron; default from the tidal onset
  double start_tidal_fraction = 0.01;
  double end_time = constants::day;    // s since periastron (the cap with end_time: converged)
  bool end_converged = false;          // end_time: converged (dem/flyby/flyby_convergence.hpp)
  ConvergenceOptions convergence;
  bool sintering = false;
  double sintering_time = 3.0 * constants::hour;
  double sintering_cohesion = 400.0;   // c_p (Pa), paper: C = 5.2 Pa
  PlanetPotential planet;
  FragmentOptions fragments;
  std::int64_t fragment_min_spheres = kDefaultFragmentMinSpheres;  // core/fragment_rule.hpp
  double statistics_min_mass = 1e6;    // kg, the paper's Fig. 1-2 threshold (log summary only)
  std::vector<double> snapshot_times;  // s since periastron
  bool checkpoints = true;
  double checkpoint_interval = 0.0;    // simulated s between checkpoints; 0 = only by wall time
  double checkpoint_wall_interval = 1800.0;  // wall s between checkpoints
  bool resume = true;
  double exposure_interval = 1800.0;   // simulated s between surface-exposure samples
  double diagnostic_interval = 0.0;    // simulated s; 0 = (end - start) / 200
  double progress_interval = 10.0;     // wall s between plain progress lines
  bool relax = true;                   // settle at the flyby's k_N first (dem/flyby/relax.hpp)
  SettleCriterion relax_criterion;
  std::optional<SpinVector> initial_spin;  // rigid rotation at the start (dem/flyby/initial_spin.hpp)
  HostStar star;
  OrbitSpec orbit;
  std::string resolved;                // resolved section YAML, as stored in the artifacts
  // The same less the keys that cannot change the result (flyby.checkpoint, flyby.
  // progress_interval): what the checkpoint key is taken over. Set by the stage's
  // configure(), which sees the scene root.
  std::string run_identity;
};

// Reads and checks the `flyby` section (ConfigError with the key's line otherwise).
FlybyConfig read_flyby_config(ConfigNode node, const SceneHeader& scene);

}  // namespace tidalfrag::dem
