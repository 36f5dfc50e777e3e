#include "dynamics/ellipsoid_area.hpp"

#include <gsl/gsl_mode.h>
#include <gsl/gsl_sf_ellint.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"

namespace tidalfrag::dynamics {

namespace {
constexpr double pi = constants::pi;
}

double ellipsoid_surface_area(double a, double b, double c) {
  if (!(a >= b && b >= c && c > 0.0) || !std::isfinite(a)) {
    std::ostringstream s;
    s << "ellipsoid_surface_area: semi-axes (" << a << ", " << b << ", " << c
      << ") m; allowed: a >= b >= c > 0";
    throw std::invalid_argument(s.str());
  }
  const double rel = (a - c) / a;
  if (rel < 1e-12) return 4.0 * pi * a * a;  // sphere
  const double sin_phi = std::sqrt(1.0 - (c / a) * (c / a));
  const double phi = std::asin(sin_phi);
  const double cos_phi = c / a;
  const double k2 = (a * a * (b * b - c * c)) / (b * b * (a * a - c * c));
  if (k2 >= 1.0 - 1e-14) {
    // Oblate spheroid a = b > c: S = 2 pi a^2 (1 + (1 - e^2)/e atanh e), e = sin phi.
    const double e = sin_phi;
    return 2.0 * pi * a * a * (1.0 + (1.0 - e * e) / e * std::atanh(e));
  }
  const double k = std::sqrt(std::max(k2, 0.0));
  const double F = gsl_sf_ellint_F(phi, k, GSL_PREC_DOUBLE);
  const double E = gsl_sf_ellint_E(phi, k, GSL_PREC_DOUBLE);
  return 2.0 * pi * c * c +
         2.0 * pi * a * b / sin_phi * (E * sin_phi * sin_phi + F * cos_phi * cos_phi);
}

double orientation_averaged_area(double a, double b, double c) {
  return 0.25 * ellipsoid_surface_area(a, b, c);
}

double maximum_projected_area(double a, double b) { return pi * a * b; }

}  // namespace tidalfrag::dynamics
