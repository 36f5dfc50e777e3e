#pragma once
// Tangential (sliding) friction: a linear spring on the accumulated tangential
// displacement s of the contact point, with its dashpot, capped by Coulomb's law
// |F_T| <= mu_S |F_N| (Cundall & Strack 1979; Schwartz et al. 2012, eq. 6-8). History:
// s (3 values), rotated into the current tangent plane every step. When the cap acts
// the spring is reset to the stretch that gives the capped force (sliding).
#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/geometry.hpp"
#include "dem/engine/contact/pair.hpp"
#include "dem/engine/material.hpp"

namespace tidalfrag::dem::contact {

struct TangentialSpring {
  static constexpr DemEffect effect = DemEffect::friction;
  static constexpr int history_width = 3;
  static constexpr HistorySpec history{"tangential_spring", "m", "tangential spring displacement (pairs x 3)"};
  static constexpr int constant_count = 1;  // the dashpot coefficient
  static constexpr bool needs_reduced_radius = false;
  static constexpr EnergyAccount energy_account = EnergyAccount::spring;
  double k = 0.0;          // k_S (N/m)
  double mu = 0.0;         // mu_S
  ViscousDamping damping;  // eps_S

  // Dashpot coefficient on the pair's reduced mass mu.
  double dashpot(double reduced_mass) const { return damping.coefficient(k, reduced_mass); }
  // Force on the pair's first sphere (ft, in the tangent plane of n). `ut` is the
  // tangential slip velocity (half step, integrates the spring over dt), `ud` the one
  // the dashpot sees, damp = dashpot(mu), `normal_magnitude` |F_N|; `s` is the history slice.
  void force(const double n[3], const double ut[3], const double ud[3], double damp,
             double normal_magnitude, double dt, double s[3], double ft[3]) const {
    rotate_into_plane(s, n);
    for (int a = 0; a < 3; ++a) s[a] += ut[a] * dt;
    for (int a = 0; a < 3; ++a) ft[a] = -k * s[a] - damp * ud[a];
    const double ft2 = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2];
    const double cap = mu * normal_magnitude;
    const bool sliding = ft2 > cap * cap;  // selects, no branch (vectorised batches)
    const double scale = sliding ? cap / std::sqrt(ft2) : 1.0;
    for (int a = 0; a < 3; ++a) {
      ft[a] *= scale;
      s[a] = sliding ? -(ft[a] + damp * ud[a]) / k : s[a];
    }
  }
  // Torques of ft acting at the contact point, l_i and l_j from the centres along n:
  // l_i n x ft on the first sphere and l_j n x ft on the second (both same sign, since
  // the second sphere feels -ft at -n from its centre).
  static void torques(const double n[3], const double ft[3], double li, double lj, double ti[3], double tj[3]) {
    double nxf[3];
    cross(n, ft, nxf);
    for (int a = 0; a < 3; ++a) {
      ti[a] = li * nxf[a];
      tj[a] = lj * nxf[a];
    }
  }
  double stored_energy(const double s[3]) const { return 0.5 * k * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]); }

  // The piece's interface (dem/engine/contact/pair.hpp).
  static TangentialSpring from(const ResolvedMaterial& m) {
    return {m.k_S, m.input.mu_S, ViscousDamping(m.input.eps_S)};
  }
  void pair_constants(const PairProperties& p, double* c) const { c[0] = dashpot(p.reduced_mass); }
  void apply(const PairKinematics& q, const double* c, double* s, double dt, PairLoad& load) const {
    const double* n = q.n;
    const double ut[3] = {q.vc[0] - q.approach * n[0], q.vc[1] - q.approach * n[1], q.vc[2] - q.approach * n[2]};
    const double ud[3] = {q.vd[0] - q.approach_d * n[0], q.vd[1] - q.approach_d * n[1],
                          q.vd[2] - q.approach_d * n[2]};
    double ft[3], ti[3], tj[3];
    force(n, ut, ud, c[0], load.normal_magnitude, dt, s, ft);
    torques(n, ft, q.li, q.lj, ti, tj);
    for (int a = 0; a < 3; ++a) {
      load.ft[a] += ft[a];
      load.ti[a] += ti[a];
      load.tj[a] += tj[a];
    }
  }
  double energy(const PairGeometry& /*g*/, const double* s) const { return stored_energy(s); }
};

}  // namespace tidalfrag::dem::contact
