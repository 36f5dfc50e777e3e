#pragma once
// Twisting resistance (Zhang et al. 2017; paper Methods): a torsion spring on the
// accumulated twist angle about the contact normal, stiffness k_T = 2 k_S (beta R_r)^2,
// with its dashpot on the reduced moment of inertia, capped at mu_T mu_S beta R_r |F_N|.
// History: the twist angle (1 value).
#include <cmath>

#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/pair.hpp"
#include "dem/engine/material.hpp"

namespace tidalfrag::dem::contact {

struct TwistingSpring {
  static constexpr DemEffect effect = DemEffect::twisting;
  static constexpr int history_width = 1;
  static constexpr HistorySpec history{"twisting_angle", "rad", "twisting spring angle"};
  static constexpr int constant_count = 1;  // the dashpot coefficient
  static constexpr bool needs_reduced_radius = true;
  static constexpr EnergyAccount energy_account = EnergyAccount::spring;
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

  // The piece's interface (dem/engine/contact/pair.hpp).
  static TwistingSpring from(const ResolvedMaterial& m) {
    return {m.k_S, m.input.mu_T, m.input.mu_S, m.input.beta, ViscousDamping(m.input.eps_S)};
  }
  void pair_constants(const PairProperties& p, double* c) const { c[0] = dashpot(p.reduced_radius, p.reduced_inertia); }
  void apply(const PairKinematics& q, const double* c, double* th, double dt, PairLoad& load) const {
    const double* n = q.n;
    const double wn = q.wrel[0] * n[0] + q.wrel[1] * n[1] + q.wrel[2] * n[2];
    const double wdn = q.wd[0] * n[0] + q.wd[1] * n[1] + q.wd[2] * n[2];
    const double m = torque(wn, wdn, q.reduced_radius, c[0], load.normal_magnitude, dt, th[0]);
    for (int a = 0; a < 3; ++a) {
      load.ti[a] += m * n[a];
      load.tj[a] -= m * n[a];
    }
  }
  double energy(const PairGeometry& g, const double* th) const { return stored_energy(g.reduced_radius, th[0]); }
};

}  // namespace tidalfrag::dem::contact
