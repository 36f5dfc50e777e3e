#pragma once
// Population mode of the drift stage: many ISOs with sizes from a power law and
// their own random ISM histories, giving the speed distribution versus size at a
// given age (compared with the stellar dispersion v_d(tau) and 'Oumuamua's ~10 km/s).
#include <vector>

#include "dynamics/drift_settings.hpp"

namespace tidalfrag::dynamics {

struct PopulationResult {
  std::vector<double> semi_minor_axis;  // c, m
  std::vector<double> semi_major_axis;  // a, m
  std::vector<double> final_speed;      // m/s at the population age
  std::vector<double> terminal_speed;   // m/s, residence-averaged medium
  // Logarithmic bins in c: edges (bins + 1) and per-bin statistics of final speed.
  std::vector<double> bin_edges;
  std::vector<double> bin_median, bin_p16, bin_p84;  // NaN for empty bins
  std::vector<std::int64_t> bin_count;
  std::vector<double> bin_fraction_below_reference;  // share with v <= reference speed
  double stellar_dispersion = 0.0;                    // v_d(age)
};

// Draws c from dN/dc ~ c^-q on [c_min, c_max] by the inverse CDF of `u` in [0, 1).
double power_law_size(double u, double c_min, double c_max, double q);

// Runs settings.population (count > 0) with `threads` OpenMP threads; the result
// depends on the seed only, not on the thread count.
PopulationResult run_population(const DriftSettings& settings, unsigned long seed, int threads);

}  // namespace tidalfrag::dynamics
