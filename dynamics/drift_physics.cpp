#include "dynamics/drift_physics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"

namespace tidalfrag::dynamics {

namespace c = tidalfrag::constants;

double DriftBody::mass() const {
  return c::pi * density * semi_major_axis * semi_minor_axis * semi_minor_axis;
}

void validate(const DriftBody& body, const std::string& where) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(where + ": " + what);
  };
  if (!(body.semi_minor_axis > 0.0) || !std::isfinite(body.semi_minor_axis)) {
    std::ostringstream s;
    s << "semi-minor axis c = " << body.semi_minor_axis << " m; allowed: finite c > 0";
    fail(s.str());
  }
  if (!(body.semi_major_axis >= body.semi_minor_axis) || !std::isfinite(body.semi_major_axis)) {
    std::ostringstream s;
    s << "semi-major axis a = " << body.semi_major_axis << " m is below c = "
      << body.semi_minor_axis << " m; allowed: a >= c > 0 (a prolate body)";
    fail(s.str());
  }
  if (!(body.density > 0.0) || !std::isfinite(body.density)) {
    std::ostringstream s;
    s << "density = " << body.density << " kg/m^3; allowed: finite rho > 0";
    fail(s.str());
  }
}

double StellarHeating::energy_gain_rate() const {
  return dispersion_speed * dispersion_speed / (2.0 * heating_time);
}

double StellarHeating::dispersion_at(double age) const {
  return dispersion_speed * std::sqrt(age / heating_time);
}

double gas_drag_coefficient(const DriftBody& body, double number_density,
                            double drag_coefficient) {
  // Cross-section pi a c over mass pi a c^2 rho: the a cancels (Methods, e_diss).
  return drag_coefficient * number_density * c::m_p / (body.semi_minor_axis * body.density);
}

double alfven_wing_coefficient(const DriftBody& body, double magnetic_field,
                               double alfven_speed) {
  // P / M with U ~ a v B over the wing resistance mu_0 v_A (Neubauer 1980).
  const double a = body.semi_major_axis;
  return a * a * magnetic_field * magnetic_field / (c::mu_0 * alfven_speed * body.mass());
}

DissipationCoefficients dissipation_coefficients(const DriftBody& body, const IsmPhase& phase,
                                                 double drag_coefficient,
                                                 const DriftEffects& effects) {
  DissipationCoefficients k;
  if (effects.has(DriftEffect::gas_drag)) k.drag = gas_drag_coefficient(body, phase.number_density, drag_coefficient);
  if (effects.has(DriftEffect::alfven_wing))
    k.alfven = alfven_wing_coefficient(body, phase.magnetic_field, phase.alfven_speed);
  return k;
}

DissipationCoefficients averaged_coefficients(const DriftBody& body,
                                              const std::vector<IsmPhase>& phases,
                                              double drag_coefficient,
                                              const DriftEffects& effects) {
  DissipationCoefficients mean;
  double total = 0.0;
  for (const auto& p : phases) total += p.residence_fraction;
  if (!(total > 0.0)) return mean;
  for (const auto& p : phases) {
    const auto k = dissipation_coefficients(body, p, drag_coefficient, effects);
    mean.drag += p.residence_fraction / total * k.drag;
    mean.alfven += p.residence_fraction / total * k.alfven;
  }
  return mean;
}

double gas_drag_terminal_speed(const DriftBody& body, double number_density,
                               double drag_coefficient, const StellarHeating& heating) {
  return std::cbrt(body.density * body.semi_minor_axis * heating.energy_gain_rate() /
                   (drag_coefficient * number_density * c::m_p));
}

double alfven_terminal_speed(const DriftBody& body, double magnetic_field, double alfven_speed,
                             const StellarHeating& heating) {
  const double a = body.semi_major_axis, cc = body.semi_minor_axis;
  return heating.dispersion_speed *
         std::sqrt(c::pi * cc * cc * body.density * c::mu_0 * alfven_speed /
                   (2.0 * a * heating.heating_time * magnetic_field * magnetic_field));
}

double combined_terminal_speed(const DissipationCoefficients& k, double energy_gain_rate) {
  if (energy_gain_rate <= 0.0) return 0.0;
  if (k.drag <= 0.0 && k.alfven <= 0.0) return std::numeric_limits<double>::infinity();
  if (k.alfven <= 0.0) return std::cbrt(energy_gain_rate / k.drag);
  if (k.drag <= 0.0) return std::sqrt(energy_gain_rate / k.alfven);
  // Newton from above: f is increasing and convex for v > 0, so iterates started at
  // the smaller single-mechanism speed decrease monotonically onto the root.
  double v = std::min(std::cbrt(energy_gain_rate / k.drag), std::sqrt(energy_gain_rate / k.alfven));
  for (int i = 0; i < 100; ++i) {
    const double f = (k.drag * v + k.alfven) * v * v - energy_gain_rate;
    const double df = (3.0 * k.drag * v + 2.0 * k.alfven) * v;
    const double step = f / df;
    v -= step;
    if (std::abs(step) <= 1e-15 * v) break;
  }
  return v;
}

}  // namespace tidalfrag::dynamics
