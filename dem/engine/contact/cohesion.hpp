#pragma once
// Cohesion (paper Methods; Sanchez & Scheeres 2014, Zhang et al. 2018): a constant
// pull c_p (2 beta R_r)^2 between touching spheres, R_r = r_i r_j / (r_i + r_j) the
// reduced radius, c_p the interparticle tensile strength. No history; the work it
// does over an overlap x is stored as -c_p (2 beta R_r)^2 x.
namespace tidalfrag::dem::contact {

struct Cohesion {
  static constexpr int history_width = 0;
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
};

}  // namespace tidalfrag::dem::contact
