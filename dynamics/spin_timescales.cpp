#include "dynamics/spin_timescales.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/tidal.hpp"

namespace tidalfrag::dynamics {

double harris_damping_time(double spin_period, double a, double b, double c,
                           double damping_constant) {
  if (!(a > 0.0 && b > 0.0 && c > 0.0))
    throw std::invalid_argument("harris_damping_time: semi-axes must be > 0");
  if (!(spin_period > 0.0))
    throw std::invalid_argument("harris_damping_time: spin period must be > 0");
  return tidal::tumbling_damping_time(spin_period, 2.0 * std::cbrt(a * b * c), damping_constant);
}

double alfven_spin_down_time(const DriftBody& body, double magnetic_field, double alfven_speed,
                             double inclination) {
  validate(body, "alfven_spin_down_time");
  const double s = std::sin(inclination);
  const double a = body.semi_major_axis, c = body.semi_minor_axis;
  const double power_per_omega2 =
      s * s * magnetic_field * magnetic_field * std::pow(a, 4) / (32.0 * constants::mu_0 * alfven_speed);
  if (!(power_per_omega2 > 0.0)) return std::numeric_limits<double>::infinity();
  const double energy_per_omega2 = constants::pi * body.density * c * c * std::pow(a, 3) / 24.0;
  return 2.0 * energy_per_omega2 / power_per_omega2;
}

}  // namespace tidalfrag::dynamics
