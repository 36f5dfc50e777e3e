#pragma once
// What one step of the engine costs, for the stages' work estimates before a run
// (the `limits.max_cpu_hours` guard and the "estimated ... core-hours" line): an upper
// guide from the portable build's benchmarks, not an ETA.
//
// Measured (docs/performance.md, 2026-12-17, commit f631724; 1 thread, portable build, jammed
// 20,000-sphere pile, all four contact pieces):
//   contacts, kicks and drift       ~2.6e-7 core-s per particle-step (bench_dem field row)
//   one Barnes-Hut evaluation       ~2.3e-6 core-s per particle at theta 0.5 (bench_gravity,
//                                   N = 20,000; scales about as (0.5 / theta)^1.5)
//   one direct-sum evaluation       ~4.0e-9 core-s per pair (bench_gravity, N = 2,000-20,000)
// A native build and dispersed flyby states run 1.3-2x faster.
#include <cstddef>
#include <string>

#include "dem/engine/simulation.hpp"

namespace tidalfrag::dem {

struct StepCost {
  double contacts = 0.0;           // core-s per particle-step
  double gravity_per_step = 0.0;   // core-s per particle-step: one evaluation / gravity_interval
  double total() const { return contacts + gravity_per_step; }
  std::string detail;              // how it was composed, for the log line
};

// Cost of one engine step per particle for these options and n particles.
StepCost engine_step_cost(const SimulationOptions& options, std::size_t n);

}  // namespace tidalfrag::dem
