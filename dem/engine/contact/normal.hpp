#pragma once
// Normal contact: a linear spring on the overlap x = r_i + r_j - d with its dashpot
// (Schwartz et al. 2012, eq. 4-5; paper Methods), always on. No history.
#include "dem/engine/contact/damping.hpp"

namespace tidalfrag::dem::contact {

struct NormalSpring {
  static constexpr int history_width = 0;
  double k = 0.0;            // k_N (N/m)
  ViscousDamping damping;    // eps_N

  // Dashpot coefficient on the pair's reduced mass mu (constant while the pair lasts).
  double dashpot(double reduced_mass) const { return damping.coefficient(k, reduced_mass); }
  // Repulsive force magnitude along the line of centres (positive pushes the pair
  // apart): k x + c v_n, with v_n the approach speed and c = dashpot(mu). May be
  // negative (the dashpot pulls while the pair separates).
  double force(double overlap, double c, double approach_speed) const { return k * overlap + c * approach_speed; }
  double stored_energy(double overlap) const { return 0.5 * k * overlap * overlap; }
};

}  // namespace tidalfrag::dem::contact
