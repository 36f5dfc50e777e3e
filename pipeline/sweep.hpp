#pragma once
// Parameter sweeps: a base scene and a grid of key paths -> one scene per point.
//
//   base: configs/fig2a_phi35.yaml      # relative to the sweep file
//   output_dir: out/sweep_fig2a         # each point writes under <output_dir>/<name>
//   grid:
//     flyby.material.preset: [phi27, phi32, phi35, phi38]
//     orbit.periastron_distance: [3.5e8 m, 4.5e8 m]
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/plan.hpp"

namespace tidalfrag::pipeline {

struct SweepPoint {
  std::string name;        // e.g. "fig2a_phi35__preset=phi27"
  std::string scene_file;  // written scene, under <output_dir>/scenes/
  std::filesystem::path output_dir;  // <sweep output_dir>/<name>: its artifacts
  // Each grid key (full path) and this point's value as written (YAML text for a list).
  std::vector<std::pair<std::string, std::string>> axis_values;
  std::string sweep_file, base_file;
  std::map<std::string, std::pair<int, int>> axis_positions;  // grid key -> its line, column in sweep_file
};

// Expands the grid (cartesian product, in the order written) and writes one scene
// file per point, under `scenes_dir` (default: <output_dir>/scenes). Errors name the
// sweep file and key.
std::vector<SweepPoint> expand_sweep(const std::string& sweep_file,
                                     const std::filesystem::path& scenes_dir = {});

// A sweep file (base + grid, no stages) rather than a scene.
bool is_sweep_file(const std::string& file);

// load_plan of one point; a ConfigError is reported at the sweep file's grid key when
// the faulty key is swept, else at the base scene's line (never the generated file).
Plan load_sweep_point(const SweepPoint& point);

// Every point loads and validates (load_sweep_point), checked before any runs: a bad
// value in the grid stops the sweep with its ConfigError (exit 2), not hours into it.
void check_sweep_points(const std::vector<SweepPoint>& points);

}  // namespace tidalfrag::pipeline
