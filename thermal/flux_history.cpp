#include "thermal/flux_history.hpp"

#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"

namespace tidalfrag::thermal {

StellarOrbitFlux::StellarOrbitFlux(const KeplerOrbit& orbit, double flux_1AU)
    : orbit_(orbit), flux_1AU_(flux_1AU) {
  if (!(flux_1AU > 0.0) || !std::isfinite(flux_1AU))
    throw std::invalid_argument("thermal: stellar flux at 1 AU must be positive");
}

double StellarOrbitFlux::flux(double t) const {
  const double x = constants::AU / orbit_.distance_at(t);
  return flux_1AU_ * x * x;
}

double StellarOrbitFlux::flux_rate(double t) const {
  const OrbitState s = orbit_.state_at(t);
  const double rdot = s.position.dot(s.velocity) / s.distance;
  const double x = constants::AU / s.distance;
  return -2.0 * flux_1AU_ * x * x * rdot / s.distance;
}

double PeriodicFlux::flux(double t) const {
  return mean_ + amplitude_ * std::cos(2.0 * constants::pi * t / period_);
}

double PeriodicFlux::flux_rate(double t) const {
  const double w = 2.0 * constants::pi / period_;
  return -amplitude_ * w * std::sin(w * t);
}

double Illumination::mu(double t) const {
  if (!spinning()) return factor;
  const double c = std::cos(2.0 * constants::pi * t / spin_period + spin_phase);
  return c > 0.0 ? factor * c : 0.0;
}

double Illumination::mu_rate(double t) const {
  if (!spinning()) return 0.0;
  const double w = 2.0 * constants::pi / spin_period;
  const double a = w * t + spin_phase;
  return std::cos(a) > 0.0 ? -factor * w * std::sin(a) : 0.0;
}

}  // namespace tidalfrag::thermal
