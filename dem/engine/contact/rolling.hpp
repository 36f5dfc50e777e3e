#pragma once
// Rolling resistance (Zhang et al. 2017, eq. 10-13; paper Methods): a torsion spring
// on the accumulated rolling angle theta_R (a vector in the tangent plane), stiffness
// k_R = k_N (beta R_r)^2, with its dashpot on the reduced moment of inertia, capped at
// mu_R beta R_r |F_N|. History: theta_R (3 values), rotated into the tangent plane.
#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/geometry.hpp"
#include "dem/engine/contact/pair.hpp"
#include "dem/engine/material.hpp"

namespace tidalfrag::dem::contact {

struct RollingSpring {
  static constexpr DemEffect effect = DemEffect::rolling;
  static constexpr int history_width = 3;
  static constexpr HistorySpec history{"rolling_angle", "rad", "rolling spring angle (pairs x 3)"};
  static constexpr int constant_count = 1;  // the dashpot coefficient
  static constexpr bool needs_reduced_radius = true;
  static constexpr EnergyAccount energy_account = EnergyAccount::spring;
  double k_N = 0.0;        // N/m; k_R = k_N (beta R_r)^2
  double mu = 0.0;         // mu_R
  double beta = 0.0;       // shape parameter
  ViscousDamping damping;  // eps_S

  double stiffness(double reduced_radius) const {
    const double br = beta * reduced_radius;
    return k_N * br * br;
  }
  // Dashpot coefficient on the pair's reduced moment of inertia I_i I_j / (I_i + I_j).
  double dashpot(double reduced_radius, double reduced_inertia) const {
    return damping.coefficient(stiffness(reduced_radius), reduced_inertia);
  }
  // Torque on the first sphere (the second feels -m). `wr` is the rolling part of the
  // relative spin (half step, integrates the angle), `wrd` the one the dashpot sees,
  // damp = dashpot(R_r, I_red).
  void torque(const double n[3], const double wr[3], const double wrd[3], double reduced_radius,
              double damp, double normal_magnitude, double dt, double th[3], double m[3]) const {
    const double br = beta * reduced_radius;
    rotate_into_plane(th, n);
    for (int a = 0; a < 3; ++a) th[a] += wr[a] * dt;
    const double kr = k_N * br * br;
    for (int a = 0; a < 3; ++a) m[a] = -kr * th[a] - damp * wrd[a];
    const double m2 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
    const double cap = mu * br * normal_magnitude;
    const bool slipping = m2 > cap * cap;  // selects, no branch (vectorised batches)
    const double scale = slipping ? cap / std::sqrt(m2) : 1.0;
    for (int a = 0; a < 3; ++a) {
      m[a] *= scale;
      th[a] = slipping ? -(m[a] + damp * wrd[a]) / kr : th[a];
    }
  }
  double stored_energy(double reduced_radius, const double th[3]) const {
    const double br = beta * reduced_radius;
    return 0.5 * k_N * br * br * (th[0] * th[0] + th[1] * th[1] + th[2] * th[2]);
  }

  // The piece's interface (dem/engine/contact/pair.hpp).
  static RollingSpring from(const ResolvedMaterial& m) {
    return {m.k_N, m.input.mu_R, m.input.beta, ViscousDamping(m.input.eps_S)};
  }
  void pair_constants(const PairProperties& p, double* c) const { c[0] = dashpot(p.reduced_radius, p.reduced_inertia); }
  void apply(const PairKinematics& q, const double* c, double* th, double dt, PairLoad& load) const {
    const double* n = q.n;
    const double wn = q.wrel[0] * n[0] + q.wrel[1] * n[1] + q.wrel[2] * n[2];
    const double wdn = q.wd[0] * n[0] + q.wd[1] * n[1] + q.wd[2] * n[2];
    const double wr[3] = {q.wrel[0] - wn * n[0], q.wrel[1] - wn * n[1], q.wrel[2] - wn * n[2]};
    const double wrd[3] = {q.wd[0] - wdn * n[0], q.wd[1] - wdn * n[1], q.wd[2] - wdn * n[2]};
    double m[3];
    torque(n, wr, wrd, q.reduced_radius, c[0], load.normal_magnitude, dt, th, m);
    for (int a = 0; a < 3; ++a) {
      load.ti[a] += m[a];
      load.tj[a] -= m[a];
    }
  }
  double energy(const PairGeometry& g, const double* th) const { return stored_energy(g.reduced_radius, th); }
};

}  // namespace tidalfrag::dem::contact
