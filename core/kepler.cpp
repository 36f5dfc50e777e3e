#include "core/kepler.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/constants.hpp"

namespace tidalfrag {

namespace {

// Stumpff functions c_k(z) = sum_j (-z)^j / (2j + k)!, k = 0..3. Series for small
// |z| (near-parabolic arcs), closed forms otherwise; c0 and c1 never cancel.
struct Stumpff {
  double c0, c1, c2, c3;
};

Stumpff stumpff(double z) {
  Stumpff s;
  if (std::abs(z) < 0.5) {
    // Horner on the series; 15 terms reach 1e-17 relative for |z| < 0.5.
    struct Coefficients {
      double inv2[15], inv3[15];  // 1/(2j+2)!, 1/(2j+3)!
      Coefficients() {
        double f = 1.0;  // running factorial
        for (int n = 1, j2 = 0, j3 = 0; n <= 2 * 14 + 3; ++n) {
          f *= n;
          if (n >= 2 && n % 2 == 0) inv2[j2++] = 1.0 / f;
          if (n >= 3 && n % 2 == 1) inv3[j3++] = 1.0 / f;
        }
      }
    };
    static const Coefficients k;
    double c2 = 0.0, c3 = 0.0;
    for (int j = 14; j >= 0; --j) {
      c2 = c2 * (-z) + k.inv2[j];
      c3 = c3 * (-z) + k.inv3[j];
    }
    s.c2 = c2;
    s.c3 = c3;
    s.c0 = 1.0 - z * c2;
    s.c1 = 1.0 - z * c3;
  } else if (z > 0) {
    double w = std::sqrt(z);
    s.c0 = std::cos(w);
    s.c1 = std::sin(w) / w;
    s.c2 = (1.0 - s.c0) / z;
    s.c3 = (1.0 - s.c1) / z;
  } else {
    double w = std::sqrt(-z);
    s.c0 = std::cosh(w);
    s.c1 = std::sinh(w) / w;
    s.c2 = (s.c0 - 1.0) / (-z);
    s.c3 = (s.c1 - 1.0) / (-z);
  }
  return s;
}

}  // namespace

double stumpff_c2(double z) { return stumpff(z).c2; }
double stumpff_c3(double z) { return stumpff(z).c3; }

KeplerOrbit::KeplerOrbit(double gravitational_parameter, double periastron_distance, double eccentricity)
    : mu_(gravitational_parameter), q_(periastron_distance), e_(eccentricity) {
  if (!(mu_ > 0) || !std::isfinite(mu_))
    throw std::invalid_argument("KeplerOrbit: gravitational parameter must be positive");
  if (!(q_ > 0) || !std::isfinite(q_))
    throw std::invalid_argument("KeplerOrbit: periastron distance must be positive, got " + std::to_string(q_));
  if (!(e_ >= 0) || !std::isfinite(e_))
    throw std::invalid_argument("KeplerOrbit: eccentricity must be >= 0, got " + std::to_string(e_));
  alpha_ = (1.0 - e_) / q_;
}

double KeplerOrbit::specific_energy() const { return -mu_ * (1.0 - e_) / (2.0 * q_); }
double KeplerOrbit::specific_angular_momentum() const { return std::sqrt(mu_ * q_ * (1.0 + e_)); }
double KeplerOrbit::periastron_speed() const { return std::sqrt((1.0 + e_) * mu_ / q_); }
double KeplerOrbit::semi_major_axis() const {
  return e_ == 1.0 ? std::numeric_limits<double>::infinity() : q_ / (1.0 - e_);
}
double KeplerOrbit::period() const {
  if (e_ >= 1.0) return std::numeric_limits<double>::infinity();
  double a = semi_major_axis();
  return 2.0 * constants::pi * std::sqrt(a * a * a / mu_);
}

namespace {

// Universal Kepler equation from periastron (radial velocity zero there):
//   sqrt(mu) t = e chi^3 c3(alpha chi^2) + q chi,   d(sqrt(mu) t)/d chi = r
//   r = q + e chi^2 c2(alpha chi^2).
struct KeplerSolution {
  double chi;
  Stumpff s;
  double r;
};

KeplerSolution solve_universal(double mu, double q, double e, double alpha, double tau /* >= 0 */) {
  const double target = std::sqrt(mu) * tau;
  auto residual = [&](double chi, Stumpff& s, double& r) {
    double z = alpha * chi * chi;
    s = stumpff(z);
    r = q + e * chi * chi * s.c2;
    return e * chi * chi * chi * s.c3 + q * chi - target;
  };
  if (target == 0.0) return {0.0, stumpff(0.0), q};
  // Bracket: F(0) < 0; grow the upper end until F > 0.
  double lo = 0.0;
  double hi = std::min(target / q, std::cbrt(6.0 * target / std::max(e, 1e-300)));
  if (!(hi > 0) || !std::isfinite(hi)) hi = target / q;
  if (alpha > 0) hi = std::min(hi, 2.0 * constants::pi / std::sqrt(alpha));  // one revolution at most
  Stumpff s;
  double r;
  int grow = 0;
  while (residual(hi, s, r) < 0.0) {
    lo = hi;
    hi *= 2.0;
    if (++grow > 200) throw std::runtime_error("Kepler solver: cannot bracket the universal anomaly");
  }
  // Safeguarded Newton (derivative r > 0, F convex for t > 0).
  double chi = 0.5 * (lo + hi);
  double best_chi = chi;
  for (int it = 0; it < 200; ++it) {
    double f = residual(chi, s, r);
    if (f > 0) hi = chi; else lo = chi;
    double step = f / r;
    double next = chi - step;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    best_chi = next;
    if (std::abs(next - chi) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(next) ||
        hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi) {
      chi = next;
      break;
    }
    chi = next;
  }
  chi = best_chi;
  double z = alpha * chi * chi;
  s = stumpff(z);
  r = q + e * chi * chi * s.c2;
  return {chi, s, r};
}

}  // namespace

OrbitState KeplerOrbit::state_at(double t) const {
  // Fold bound orbits into (-P/2, P/2]; remainder() is exact and odd, so the state
  // at -t stays the mirror image of the state at +t.
  if (e_ < 1.0) t = std::remainder(t, period());
  const double tau = std::abs(t);
  KeplerSolution sol = solve_universal(mu_, q_, e_, alpha_, tau);
  const double chi = sol.chi;
  const double sqrt_mu = std::sqrt(mu_);
  const double v0 = periastron_speed();
  OrbitState state;
  // Lagrange coefficients in cancellation-free form:
  //   x = q f = q - chi^2 c2,   y = g v0 = v0 q chi c1 / sqrt(mu)
  //   vx = fdot q = -sqrt(mu) chi c1 / r,   vy = gdot v0 = v0 q c0 / r
  double x = q_ - chi * chi * sol.s.c2;
  double y = v0 * q_ * chi * sol.s.c1 / sqrt_mu;
  double vx = -sqrt_mu * chi * sol.s.c1 / sol.r;
  double vy = v0 * q_ * sol.s.c0 / sol.r;
  if (t < 0) {
    y = -y;
    vx = -vx;
  }
  state.position = Eigen::Vector3d(x, y, 0.0);
  state.velocity = Eigen::Vector3d(vx, vy, 0.0);
  state.distance = sol.r;
  state.true_anomaly = std::atan2(y, x);
  return state;
}

double KeplerOrbit::distance_at(double t) const {
  if (e_ < 1.0) t = std::remainder(t, period());
  return solve_universal(mu_, q_, e_, alpha_, std::abs(t)).r;
}

double KeplerOrbit::true_anomaly_at(double t) const { return state_at(t).true_anomaly; }

double KeplerOrbit::time_at_distance(double r) const {
  if (r < q_) throw std::invalid_argument("time_at_distance: r is below the periastron distance");
  if (e_ < 1.0) {
    double apo = q_ * (1.0 + e_) / (1.0 - e_);
    if (r > apo * (1.0 + 1e-15)) throw std::invalid_argument("time_at_distance: r is beyond the apoastron");
    r = std::min(r, apo);
  }
  if (r == q_) return 0.0;
  // Solve r(chi) = q + e chi^2 c2(alpha chi^2) for chi > 0; dr/dchi = e chi c1.
  auto radius = [&](double chi) { return q_ + e_ * chi * chi * stumpff(alpha_ * chi * chi).c2; };
  double lo = 0.0, hi = std::sqrt(2.0 * (r - q_) / std::max(e_, 1e-300));
  if (alpha_ > 0) hi = std::min(hi, constants::pi / std::sqrt(alpha_));
  int grow = 0;
  while (radius(hi) < r) {
    lo = hi;
    hi *= 2.0;
    if (alpha_ > 0) hi = std::min(hi, constants::pi / std::sqrt(alpha_));
    if (++grow > 200) break;
  }
  double chi = hi;
  for (int it = 0; it < 200; ++it) {
    Stumpff s = stumpff(alpha_ * chi * chi);
    double f = q_ + e_ * chi * chi * s.c2 - r;
    if (f > 0) hi = chi; else lo = chi;
    double d = e_ * chi * s.c1;
    double next = d > 0 ? chi - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - chi) <= 4.0 * std::numeric_limits<double>::epsilon() * next) {
      chi = next;
      break;
    }
    chi = next;
  }
  Stumpff s = stumpff(alpha_ * chi * chi);
  return (e_ * chi * chi * chi * s.c3 + q_ * chi) / std::sqrt(mu_);
}

}  // namespace tidalfrag
