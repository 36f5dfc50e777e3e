// Drift benchmarks: accuracy versus cost of each GSL stepper on the stiff extreme
// case, and throughput of the population scene. Prints its figures.
// Usage: bench_dynamics [population_scene.yaml] [output_dir]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/scene.hpp"
#include "dynamics/drift_integrator.hpp"
#include "dynamics/drift_settings.hpp"
#include "dynamics/population.hpp"

using namespace tidalfrag::dynamics;
namespace c = tidalfrag::constants;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  // n = 1e12 m^-3, B = 10 nT, 10 Gyr from 1,000 km/s: an initial decay ~1e5 times
  // faster than the span.
  DriftProblem p;
  p.body = {100.0, 10.0, 1000.0};
  p.heating = {1e4, c::Gyr};
  p.phases = {{"dense_cloud", 1e12, 1e-8, 1e3, 1.0}};
  p.age = 10 * c::Gyr;
  p.history = {{0.0, p.age, 0}};
  p.initial_speed = 1e6;
  const double v_closed = combined_terminal_speed(
      {gas_drag_coefficient(p.body, 1e12, 1.0), alfven_wing_coefficient(p.body, 1e-8, 1e3)},
      p.heating.energy_gain_rate());
  std::printf("stiff drift case: terminal %.6f km/s (closed form)\n", v_closed / 1e3);
  std::printf("%-8s %8s %10s %12s %12s\n", "stepper", "rtol", "steps", "time_us", "rel_error");
  for (const auto& stepper : known_steppers()) {
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      IntegratorSettings s;
      s.stepper = stepper;
      s.relative_tolerance = rtol;
      const auto t0 = Clock::now();
      const int reps = 20;
      DriftResult r;
      for (int k = 0; k < reps; ++k) r = integrate_drift(p, s, {p.age});
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / reps;
      std::printf("%-8s %8.0e %10lld %12.1f %12.2e\n", stepper.c_str(), rtol, r.steps, us,
                  std::abs(r.final_speed / v_closed - 1));
    }
  }

  const std::string scene = argc > 1 ? argv[1]
                                     : std::string(TIDALFRAG_SOURCE_DIR) + "/configs/drift_population.yaml";
  auto root = tidalfrag::ConfigNode::load_file(scene);
  auto header = tidalfrag::read_scene_header(root, {"aggregate", "flyby", "thermal", "drift", "outgassing"});
  const auto settings = read_drift_settings(root.child("drift"));
  for (int threads : {1, 2}) {
    const auto t0 = Clock::now();
    const auto pop = run_population(settings, static_cast<unsigned long>(header.seed), threads);
    const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("\npopulation %s: %zu ISOs, %d threads: %.2f s (%.0f ISOs/s)\n", scene.c_str(),
                pop.final_speed.size(), threads, sec, pop.final_speed.size() / sec);
    if (threads != 1) continue;
    std::printf("v_d(age) = %.2f km/s, reference %.1f km/s\n", pop.stellar_dispersion / 1e3,
                settings.population.reference_speed / 1e3);
    std::printf("%10s %10s %6s %10s %10s %10s %8s\n", "c_lo_m", "c_hi_m", "N", "p16_kms", "med_kms",
                "p84_kms", "f<=ref");
    for (std::size_t b = 0; b + 1 < pop.bin_edges.size(); ++b)
      std::printf("%10.3g %10.3g %6lld %10.2f %10.2f %10.2f %8.2f\n", pop.bin_edges[b],
                  pop.bin_edges[b + 1], static_cast<long long>(pop.bin_count[b]),
                  pop.bin_p16[b] / 1e3, pop.bin_median[b] / 1e3, pop.bin_p84[b] / 1e3,
                  pop.bin_fraction_below_reference[b]);
  }
  return 0;
}
