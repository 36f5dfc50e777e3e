#pragma once
// Normal contact: a linear spring on the overlap x = r_i + r_j - d with its dashpot
// (Schwartz et al. 2012, eq. 4-5; paper Methods), always on. No history.
#include <cmath>

#include "core/constants.hpp"
#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/pair.hpp"
#include "dem/engine/material.hpp"

namespace tidalfrag::dem::contact {

struct NormalSpring {
  static constexpr const char* name = "linear";  // flyby.material.normal_law
  static constexpr int history_width = 0;
  static constexpr HistorySpec history{};
  static constexpr int constant_count = 1;       // the dashpot coefficient
  static constexpr bool needs_reduced_radius = false;
  static constexpr EnergyAccount energy_account = EnergyAccount::spring;
  double k = 0.0;            // k_N (N/m)
  ViscousDamping damping;    // eps_N

  // Dashpot coefficient on the pair's reduced mass mu (constant while the pair lasts).
  double dashpot(double reduced_mass) const { return damping.coefficient(k, reduced_mass); }
  // Repulsive force magnitude along the line of centres (positive pushes the pair
  // apart): k x + c v_n, with v_n the approach speed and c = dashpot(mu). May be
  // negative (the dashpot pulls while the pair separates).
  double force(double overlap, double c, double approach_speed) const { return k * overlap + c * approach_speed; }
  double stored_energy(double overlap) const { return 0.5 * k * overlap * overlap; }

  // The slot's interface (dem/engine/contact/pair.hpp).
  static NormalSpring from(const ResolvedMaterial& m) { return {m.k_N, ViscousDamping(m.input.eps_N)}; }
  // Damped half period of the pair of reduced mass mu (Schwartz et al. 2012, eq. 5):
  // t_c = pi / sqrt(k/mu - (c / 2 mu)^2), c = dashpot(mu).
  double contact_time(double reduced_mass) const {
    const double c = dashpot(reduced_mass);
    const double w2 = k / reduced_mass - (c / (2.0 * reduced_mass)) * (c / (2.0 * reduced_mass));
    return constants::pi / std::sqrt(w2);
  }
  // The contact time of the lightest pair (mu = m_min / 2), the one that sets the step.
  static void resolve(const PileExtremes& pile, ResolvedMaterial& r) {
    r.contact_time = from(r).contact_time(0.5 * pile.smallest_mass);
  }
  void pair_constants(const PairProperties& p, double* c) const { c[0] = dashpot(p.reduced_mass); }
  void apply(const PairKinematics& q, const double* c, double* /*history*/, double /*dt*/, PairLoad& load) const {
    const double normal = force(q.overlap, c[0], q.approach_d);
    load.normal_magnitude = std::fabs(normal);
    load.fn = -normal;  // pushes i away from j
  }
  double energy(const PairGeometry& g, const double* /*history*/) const { return stored_energy(g.overlap); }
};

}  // namespace tidalfrag::dem::contact
