#include "dem/engine/gravity/source_checks.hpp"

#include <cmath>
#include <stdexcept>

#include <omp.h>

namespace tidalfrag::dem::detail {

void check_gravity_sources(const GravitySources& s, const std::string& solver) {
  if (s.n == 0) return;
  if (!s.x || !s.y || !s.z || !s.mass || !s.radius) {
    throw std::invalid_argument(solver + " gravity: GravitySources has n = " +
                                std::to_string(s.n) +
                                " but a null x/y/z/mass/radius pointer; all five are required");
  }
  for (std::size_t i = 0; i < s.n; ++i) {
    if (s.id && s.id[i] >= s.n)
      throw std::invalid_argument(solver + " gravity: source " + std::to_string(i) + " has id " +
                                  std::to_string(s.id[i]) + ", not below the source count " +
                                  std::to_string(s.n));
    // The softened kernel divides by r_i + r_j, so radii must be positive.
    if (!(s.radius[i] > 0.0) || !std::isfinite(s.radius[i])) {
      throw std::invalid_argument(solver + " gravity: particle " + std::to_string(i) +
                                  " has radius " + std::to_string(s.radius[i]) +
                                  " m; radii must be finite and > 0");
    }
    if (!(s.mass[i] >= 0.0) || !std::isfinite(s.mass[i])) {
      throw std::invalid_argument(solver + " gravity: particle " + std::to_string(i) +
                                  " has mass " + std::to_string(s.mass[i]) +
                                  " kg; masses must be finite and >= 0");
    }
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.z[i])) {
      throw std::invalid_argument(solver + " gravity: particle " + std::to_string(i) +
                                  " has a non-finite position; check the integrator upstream");
    }
  }
}

void check_gravity_options(const GravityOptions& options, const std::string& solver) {
  if (!(options.G > 0.0) || !std::isfinite(options.G)) {
    throw std::invalid_argument(solver + " gravity: G = " + std::to_string(options.G) +
                                " must be finite and > 0");
  }
  if (options.threads < 0) {
    throw std::invalid_argument(solver + " gravity: threads = " +
                                std::to_string(options.threads) +
                                "; allowed: 0 (OpenMP default) or a positive count");
  }
  if (solver == "tree") {
    if (!(options.opening_angle > 0.0 && options.opening_angle <= 1.5)) {
      throw std::invalid_argument("tree gravity: opening_angle = " +
                                  std::to_string(options.opening_angle) +
                                  "; allowed range (0, 1.5] (0.5 is the usual choice)");
    }
    if (options.leaf_size < 1 || options.leaf_size > 256) {
      throw std::invalid_argument("tree gravity: leaf_size = " +
                                  std::to_string(options.leaf_size) + "; allowed 1 .. 256");
    }
  }
}

int gravity_threads(const GravityOptions& options) {
  return options.threads > 0 ? options.threads : omp_get_max_threads();
}

}  // namespace tidalfrag::dem::detail
