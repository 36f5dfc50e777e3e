#pragma once
// Cohesion (paper Methods; Sanchez & Scheeres 2014, Zhang et al. 2018): a constant
// pull c_p (2 beta R_r)^2 between touching spheres, R_r = r_i r_j / (r_i + r_j) the
// reduced radius, c_p the interparticle tensile strength. No history; the work it
// does over an overlap x is stored as -c_p (2 beta R_r)^2 x.
#include "dem/engine/contact/pair.hpp"
#include "dem/engine/material.hpp"

namespace tidalfrag::dem::contact {

struct Cohesion {
  static constexpr DemEffect effect = DemEffect::cohesion;
  static constexpr int history_width = 0;
  static constexpr HistorySpec history{};
  static constexpr int constant_count = 0;
  static constexpr bool needs_reduced_radius = false;
  static constexpr EnergyAccount energy_account = EnergyAccount::cohesion;
  double c_p = 0.0;   // Pa
  double beta = 0.0;  // shape parameter

  // Attractive force magnitude (N) of a pair of radii r_i, r_j (sum s = r_i + r_j).
  double force(double ri, double rj, double s) const {
    return c_p * (2.0 * beta * ri * rj / s) * (2.0 * beta * ri * rj / s);
  }
  double stored_energy(double ri, double rj, double overlap) const {
    const double br = beta * ri * rj / (ri + rj);
    return -c_p * 4.0 * br * br * overlap;
  }

  // The piece's interface (dem/engine/contact/pair.hpp).
  static Cohesion from(const ResolvedMaterial& m) { return {m.input.cohesion, m.input.beta}; }
  void pair_constants(const PairProperties& /*p*/, double* /*c*/) const {}
  void apply(const PairKinematics& q, const double* /*c*/, double* /*history*/, double /*dt*/, PairLoad& load) const {
    load.fn += force(q.ri, q.rj, q.s);  // towards j
  }
  double energy(const PairGeometry& g, const double* /*history*/) const { return stored_energy(g.ri, g.rj, g.overlap); }
};

}  // namespace tidalfrag::dem::contact
