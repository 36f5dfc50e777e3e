#pragma once
// Twisting resistance (Zhang et al. 2017; paper Methods): a torsion spring on the
// accumulated twist angle about the contact normal, stiffness k_T = 2 k_S (beta R_r)^2,
// with its dashpot on the reduced moment of inertia, capped at mu_T mu_S beta R_r |F_N|.
// History: the twist angle (1 value).
#include <cmath>

#include "dem/engine/contact/damping.hpp"

namespace tidalfrag::dem::contact {

struct TwistingSpring {
  static constexpr int history_width = 1;
  double k_S = 0.0;        // N/m; k_T = 2 k_S (beta R_r)^2
  double mu_T = 0.0;
  double mu_S = 0.0;       // the cap scales with mu_T mu_S
  double beta = 0.0;
  ViscousDamping damping;  // eps_S

  double stiffness(double reduced_radius) const {
    const double br = beta * reduced_radius;
    return 2.0 * k_S * br * br;
  }
  // Dashpot coefficient on the pair's reduced moment of inertia.
  double dashpot(double reduced_radius, double reduced_inertia) const {
    return damping.coefficient(stiffness(reduced_radius), reduced_inertia);
  }
  // Torque about n on the first sphere (the second feels the opposite). `wn` is the
  // relative spin about n (half step), `wdn` the one the dashpot sees, damp =
  // dashpot(R_r, I_red); `th` the history.
  double torque(double wn, double wdn, double reduced_radius, double damp, double normal_magnitude, double dt,
                double& th) const {
    const double br = beta * reduced_radius;
    th += wn * dt;
    const double kt = 2.0 * k_S * br * br;
    double m = -kt * th - damp * wdn;
    const double cap = mu_T * mu_S * br * normal_magnitude;
    const bool slipping = std::fabs(m) > cap;  // selects, no branch (vectorised batches)
    m = slipping ? std::copysign(cap, m) : m;
    th = slipping ? -(m + damp * wdn) / kt : th;
    return m;
  }
  double stored_energy(double reduced_radius, double th) const {
    const double br = beta * reduced_radius;
    return 0.5 * 2.0 * k_S * br * br * th * th;
  }
};

}  // namespace tidalfrag::dem::contact
