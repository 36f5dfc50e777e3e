#include "dynamics/population.hpp"

#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/number_format.hpp"
#include "dynamics/gsl_handles.hpp"

namespace tidalfrag::dynamics {

double power_law_size(double u, double c_min, double c_max, double q) {
  if (std::abs(q - 1.0) < 1e-12) return c_min * std::pow(c_max / c_min, u);
  const double s = 1.0 - q;
  const double lo = std::pow(c_min, s), hi = std::pow(c_max, s);
  return std::pow(lo + u * (hi - lo), 1.0 / s);
}

namespace {
double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double x = p * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - i) * (v[j] - v[i]);
}
}  // namespace

PopulationResult run_population(const DriftSettings& s, unsigned long seed, int threads) {
  const auto& P = s.population;
  if (P.count <= 0) throw std::invalid_argument("run_population: drift.population.count must be > 0");
  const std::size_t n = static_cast<std::size_t>(P.count);
  PopulationResult r;
  r.semi_minor_axis.resize(n);
  r.semi_major_axis.resize(n);
  r.final_speed.resize(n);
  r.terminal_speed.resize(n);

  // Sizes and shapes from one stream, histories from one stream per ISO, so that
  // any thread count gives the same population.
  {
    GslRng rng = make_rng(seed, 0);
    for (std::size_t i = 0; i < n; ++i) {
      r.semi_minor_axis[i] =
          power_law_size(gsl_rng_uniform(rng.get()), P.minimum_size, P.maximum_size, P.size_index);
      const double aspect =
          P.minimum_aspect + gsl_rng_uniform(rng.get()) * (P.maximum_aspect - P.minimum_aspect);
      r.semi_major_axis[i] = r.semi_minor_axis[i] / aspect;
    }
  }

  std::string first_error;
#pragma omp parallel for num_threads(std::max(threads, 1)) schedule(dynamic, 4)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
    try {
      GslRng rng = make_rng(seed, static_cast<unsigned long>(i) + 1);
      const DriftProblem pb =
          make_drift_problem(s, {r.semi_major_axis[i], r.semi_minor_axis[i], P.density}, P.initial_speed, P.age,
                             rng.get());
      const auto res = integrate_drift(pb, s.integrator, {P.age}, s.terminal_tolerance);
      r.final_speed[i] = res.final_speed;
      r.terminal_speed[i] = res.reference_terminal_speed;
    } catch (const std::exception& e) {
#pragma omp critical(tidalfrag_population_error)
      if (first_error.empty())
        first_error = "population ISO " + std::to_string(i) + " (c = " +
                      readable_number(r.semi_minor_axis[i]) + " m): " + e.what();
    }
  }
  if (!first_error.empty()) throw std::runtime_error(first_error);

  const int bins = P.size_bins;
  const double l0 = std::log(P.minimum_size), l1 = std::log(P.maximum_size);
  for (int b = 0; b <= bins; ++b) r.bin_edges.push_back(std::exp(l0 + (l1 - l0) * b / bins));
  std::vector<std::vector<double>> in_bin(bins);
  for (std::size_t i = 0; i < n; ++i) {
    int b = static_cast<int>((std::log(r.semi_minor_axis[i]) - l0) / (l1 - l0) * bins);
    in_bin[std::clamp(b, 0, bins - 1)].push_back(r.final_speed[i]);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& v : in_bin) {
    r.bin_count.push_back(static_cast<std::int64_t>(v.size()));
    if (v.empty()) {
      r.bin_median.push_back(nan);
      r.bin_p16.push_back(nan);
      r.bin_p84.push_back(nan);
      r.bin_fraction_below_reference.push_back(nan);
      continue;
    }
    r.bin_median.push_back(quantile(v, 0.5));
    r.bin_p16.push_back(quantile(v, 0.16));
    r.bin_p84.push_back(quantile(v, 0.84));
    const auto below = std::count_if(v.begin(), v.end(),
                                     [&](double x) { return x <= P.reference_speed; });
    r.bin_fraction_below_reference.push_back(static_cast<double>(below) / v.size());
  }
  r.stellar_dispersion = s.heating.dispersion_at(P.age);
  return r;
}

}  // namespace tidalfrag::dynamics
