#pragma once
// Hertz normal contact (Hertz 1882; Johnson 1985, section 4.2), the normal law
// `normal_law: hertz` (docs/model.md section 4): for an overlap x of spheres of reduced
// radius R* = r_i r_j / (r_i + r_j) and effective modulus E*,
//     F_el = (4/3) E* sqrt(R*) x^(3/2),      stored (8/15) E* sqrt(R*) x^(5/2),
// with the dashpot on the local stiffness S_n = dF_el/dx = 2 E* sqrt(R* x) (Tsuji et al.
// 1992): F_d = sqrt(5/6) f(eps_N) sqrt(S_n mu) v_n, f the damping factor of
// dem/engine/contact/damping.hpp, mu the reduced mass. Per pair the constants are
// K = (4/3) E* sqrt(R*) and c_0 = f(eps_N) sqrt((5/3) E* mu) R*^(1/4), so that
//     F = K x sqrt(x) + c_0 x^(1/4) v_n.
// The elastic contact time of a head-on impact at speed v is
//     t_c = 2.87 (mu^2 / (R* E*^2 v))^(1/5)                   (Johnson 1985, eq. 11.24).
// No history. The tangential, rolling and twisting springs keep their linear stiffnesses
// (k_S, k_N (beta R_r)^2) from k_N.
#include <cmath>

#include "dem/engine/contact/damping.hpp"
#include "dem/engine/contact/pair.hpp"
#include "dem/engine/material.hpp"

namespace tidalfrag::dem::contact {

struct HertzSpring {
  static constexpr const char* name = "hertz";  // flyby.material.normal_law
  static constexpr int history_width = 0;
  static constexpr HistorySpec history{};
  static constexpr int constant_count = 2;      // K, c_0
  static constexpr bool needs_reduced_radius = false;
  static constexpr EnergyAccount energy_account = EnergyAccount::spring;

  double modulus = 0.0;    // E* (Pa)
  ViscousDamping damping;  // eps_N

  // K = (4/3) E* sqrt(R*) (N/m^1.5).
  double stiffness(double reduced_radius) const { return 4.0 / 3.0 * modulus * std::sqrt(reduced_radius); }
  // c_0 = f(eps) sqrt((5/3) E* mu) R*^(1/4) (N s / m^1.25).
  double dashpot(double reduced_mass, double reduced_radius) const {
    return damping.factor * std::sqrt(5.0 / 3.0 * modulus * reduced_mass) * std::sqrt(std::sqrt(reduced_radius));
  }
  // Repulsive force magnitude (positive pushes the pair apart): K x^(3/2) + c_0 x^(1/4) v_n.
  static double force(double overlap, double K, double c0, double approach_speed) {
    const double root = std::sqrt(overlap);
    return K * overlap * root + c0 * std::sqrt(root) * approach_speed;
  }
  // (8/15) E* sqrt(R*) x^(5/2).
  double stored_energy(double reduced_radius, double overlap) const {
    return 8.0 / 15.0 * modulus * std::sqrt(reduced_radius) * overlap * overlap * std::sqrt(overlap);
  }
  // Elastic contact time of a head-on impact at speed v: 2.87 (mu^2 / (R* E*^2 v))^(1/5).
  double contact_time(double reduced_mass, double reduced_radius, double speed) const {
    return 2.87 * std::pow(reduced_mass * reduced_mass / (reduced_radius * modulus * modulus * speed), 0.2);
  }

  // The slot's interface (dem/engine/contact/pair.hpp).
  static HertzSpring from(const ResolvedMaterial& m) { return {m.effective_modulus, ViscousDamping(m.input.eps_N)}; }
  // E* from the rule that sets k_N (dem/engine/material.hpp): the two heaviest spheres
  // (mu = m_max/2, R* = r_max/2) meeting at the impact speed v overlap by x =
  // max_overlap_fraction of the smallest radius, (1/2) mu v^2 = (8/15) E* sqrt(R*) x^(5/2);
  // the contact time is the lightest pair's (mu = m_min/2, R* = r_min/2) at v, the shortest.
  static void resolve(const PileExtremes& pile, ResolvedMaterial& r) {
    const double v = impact_speed(r.input, *pile.particles);
    const double x = r.input.max_overlap_fraction * r.smallest_radius;
    const double mu_max = 0.5 * pile.largest_mass, rr_max = 0.5 * r.largest_radius;
    r.impact_speed = v;
    r.effective_modulus = r.input.effective_modulus > 0.0
                              ? r.input.effective_modulus
                              : 15.0 / 16.0 * mu_max * v * v / (std::sqrt(rr_max) * x * x * std::sqrt(x));
    r.contact_time = from(r).contact_time(0.5 * pile.smallest_mass, 0.5 * r.smallest_radius, v);
  }
  void pair_constants(const PairProperties& p, double* c) const {
    c[0] = stiffness(p.reduced_radius);
    c[1] = dashpot(p.reduced_mass, p.reduced_radius);
  }
  void apply(const PairKinematics& q, const double* c, double* /*history*/, double /*dt*/, PairLoad& load) const {
    const double normal = force(q.overlap, c[0], c[1], q.approach_d);
    load.normal_magnitude = std::fabs(normal);
    load.fn = -normal;  // pushes i away from j
  }
  double energy(const PairGeometry& g, const double* /*history*/) const {
    return stored_energy(g.reduced_radius, g.overlap);
  }
};

}  // namespace tidalfrag::dem::contact
