#pragma once
// The one damping law of the contact model: a linear dashpot whose coefficient on a
// spring k acting on an effective mass (or moment of inertia) m gives the coefficient
// of restitution eps for a free linear oscillator,
//     c = f(eps) sqrt(k m),   f(eps) = 2 |ln eps| / sqrt(pi^2 + ln^2 eps)
// (e.g. Schwartz et al. 2012, eq. 5). The normal spring uses eps_N; the tangential,
// rolling and twisting springs use eps_S. It stores no energy and keeps no history.
#include <cmath>

namespace tidalfrag::dem::contact {

struct ViscousDamping {
  static constexpr int history_width = 0;
  double factor = 0.0;  // f(eps)

  static double factor_for(double eps) {
    const double l = std::log(eps);
    return 2.0 * std::fabs(l) / std::sqrt(M_PI * M_PI + l * l);
  }
  ViscousDamping() = default;
  explicit ViscousDamping(double eps) : factor(factor_for(eps)) {}

  // Dashpot coefficient c (N s/m, or N m s for a torque spring).
  double coefficient(double k, double m) const { return factor * std::sqrt(k * m); }
  // Dashpot force (or torque) opposing a relative velocity v: -c v.
  double force(double k, double m, double v) const { return -coefficient(k, m) * v; }
  static constexpr double stored_energy() { return 0.0; }
};

}  // namespace tidalfrag::dem::contact
