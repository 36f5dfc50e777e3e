#pragma once
// Tangential (sliding) friction: a linear spring on the accumulated tangential
// displacement s of the contact point, with its dashpot, capped by Coulomb's law
// |F_T| <= mu_S |F_N| (Cundall & Strack 1979; Schwartz et al. 2012, eq. 6-8). History:
// s (3 values), rotated into the current tangent plane every step. When the cap acts
// the spring is reset to the stretch that gives the capped force (sliding).
#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/geometry.hpp"

namespace tidalfrag::dem::contact {

struct TangentialSpring {
  static constexpr int history_width = 3;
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
};

}  // namespace tidalfrag::dem::contact
