#pragma once
// Pair kernel shared by the direct sum and the tree's leaf interactions (see gravity.hpp).
//
// For a source of mass m at distance r (squared: r2) from the target, with contact
// distance s = r_target + r_source, the target's acceleration is
//   a = -G m * force_factor(r2, s) * (x_target - x_source)
// and its potential phi = -G m * potential_factor(r2, s).
// Outside contact (r >= s) these are the Newtonian 1/r^3 and 1/r; inside, the
// polynomial that matches force and force derivative at r = s (C1 at contact):
//   force factor  (5/2 - 3/2 u^2) / s^3,            u = r/s,
//   potential     (15/8 - 5/4 u^2 + 3/8 u^4) / s,   so that -d(phi)/dr = force.
#include <cmath>

namespace tidalfrag::dem::kernel {

inline double force_factor(double r2, double s) {
  const double s2 = s * s;
  if (r2 >= s2) {
    const double inv_r = 1.0 / std::sqrt(r2);
    return inv_r * inv_r * inv_r;
  }
  const double u2 = r2 / s2;
  return (2.5 - 1.5 * u2) / (s2 * s);
}

inline double potential_factor(double r2, double s) {
  const double s2 = s * s;
  if (r2 >= s2) return 1.0 / std::sqrt(r2);
  const double u2 = r2 / s2;
  return (1.875 - 1.25 * u2 + 0.375 * u2 * u2) / s;
}

}  // namespace tidalfrag::dem::kernel
