#pragma once
// Parameter sweeps: a base scene and a grid of key paths -> one scene per point.
//
//   base: configs/fig2a_phi35.yaml      # relative to the sweep file
//   output_dir: out/sweep_fig2a         # each point writes under <output_dir>/<name>
//   grid:
//     flyby.material.preset: [phi27, phi32, phi35, phi38]
//     orbit.periastron_distance: [3.5e8 m, 4.5e8 m]
#include <string>
#include <vector>

namespace tidalfrag::pipeline {

struct SweepPoint {
  std::string name;        // e.g. "fig2a_phi35__preset=phi27"
  std::string scene_file;  // written scene, under <output_dir>/scenes/
};

// Expands the grid (cartesian product, in the order written) and writes one scene
// file per point. Errors name the sweep file and key.
std::vector<SweepPoint> expand_sweep(const std::string& sweep_file);

}  // namespace tidalfrag::pipeline
