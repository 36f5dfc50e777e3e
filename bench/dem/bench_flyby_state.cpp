// Throughput of the DEM engine on a real flyby state: a flyby checkpoint
// (flyby_checkpoint/simulation.h5), stepped on without the tide, with the flyby
// scenes' contact law (phi35, all four pieces) and gravity settings, and with the tide
// of the Figure scenes' star (0.5 M_sun, 1 - e_0 = 1e-6) when --tide D_P names the
// periastron distance (m) of the run. Where a benchmark
// pile is jammed, a flyby after periastron is dispersed: fragments drifting apart,
// single spheres among them, and neighbour rebuilds set by the fastest spheres
// (docs/performance.md, "Where a paper-resolution flyby spends its time").
//
//   build/bench/dem/bench_flyby_state CHECKPOINT [--steps N] [--threads T] [--skin F] [--tide D_P]
//
// Prints steps/s, particle-steps/s, the neighbour rebuilds per 1,000 steps and the
// phase split.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "dem/engine/build_info.hpp"
#include "dem/engine/material.hpp"
#include "dem/engine/simulation.hpp"
#include "dem/scene/engine_sections.hpp"
#include "dem/flyby/tidal_field.hpp"

using namespace tidalfrag;
using namespace tidalfrag::dem;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CHECKPOINT [--steps N] [--threads T] [--skin F] [--tide D_P]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  long steps = 2000;
  int threads = 2;
  double skin = 0.25;
  double tide_periastron = 0.0;  // m; 0: no tide
  for (int a = 2; a + 1 < argc; a += 2) {
    const std::string key = argv[a];
    if (key == "--steps") steps = std::atol(argv[a + 1]);
    else if (key == "--threads") threads = std::atoi(argv[a + 1]);
    else if (key == "--skin") skin = std::atof(argv[a + 1]);
    else if (key == "--tide") tide_periastron = std::atof(argv[a + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  const DemEffects effects = {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling, DemEffect::twisting};
  ConfigNode material = ConfigNode::load_string("preset: phi35\nmax_overlap_fraction: 0.05\n", "bench");
  const std::string integration_text = "gravity_solver: tree\nopening_angle: 0.5\ngravity_interval: 50\nskin_fraction: " +
                                       std::to_string(skin) + "\n";
  ConfigNode integration = ConfigNode::load_string(integration_text, "bench");
  SimulationOptions options = read_integration(integration, effects);
  options.threads = threads;
  Simulation sim = Simulation::read_checkpoint(path, read_material(material), options);
  const std::size_t n = sim.particles().size();
  if (tide_periastron > 0.0) {
    const double star = 0.5 * constants::M_sun;
    double body = 0.0;
    for (double m : sim.particles().mass) body += m;
    sim.add_external_field(std::make_shared<StellarTide>(
        star, make_reference_orbit(star, body, tide_periastron, 1.0 - 1e-6), threads));
  }
  const Diagnostics before = sim.quick_diagnostics();
  const auto t0 = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s) sim.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Diagnostics after = sim.quick_diagnostics();
  const double rebuilds = static_cast<double>(after.neighbour_rebuilds - before.neighbour_rebuilds);
  const PhaseTimings& ph = after.timings;
  const double phases = ph.neighbours + ph.contacts + ph.gravity + ph.external + ph.integration;
  std::printf("# %s, %s, %d threads, skin %.2f, N = %zu, %ld steps of %.4g s, %s\n", path.c_str(),
              build_instruction_set().c_str(), threads, skin, n, steps, sim.time_step(),
              tide_periastron > 0.0 ? ("tide at d_p " + std::to_string(tide_periastron) + " m").c_str() : "no tide");
  std::printf("steps/s %.1f  particle-steps/s %.3g  contacts %zu (%.2f per sphere)  rebuilds per 1000 steps %.1f\n",
              steps / wall, steps * static_cast<double>(n) / wall, after.contact_count,
              static_cast<double>(after.contact_count) / n, 1000.0 * rebuilds / steps);
  if (phases > 0)
    std::printf("phases: neighbours %.0f%%  contacts %.0f%%  gravity %.0f%%  external %.0f%%  integration %.0f%%\n",
                100 * ph.neighbours / phases, 100 * ph.contacts / phases, 100 * ph.gravity / phases,
                100 * ph.external / phases, 100 * ph.integration / phases);
  return 0;
}
