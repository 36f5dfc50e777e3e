#pragma once
// The star's tide on the rubble pile (docs/model.md section 6; paper, Methods "Soft-sphere
// discrete element model" and "Ejection condition").
//
// Particles are integrated as offsets x from the aggregate's reference centre of mass
// R(t), which moves on the reference Kepler orbit of core/kepler.hpp (a non-rotating
// frame). The star is a point mass, so each particle feels the differential
// acceleration
//     a(x) = -GM [ (R + x)/|R + x|^3 - R/|R|^3 ].
// Offsets of 100 m sit 3.5e8 m from the star (|x|/|R| ~ 3e-7): the two terms agree
// to 7 digits and the direct difference keeps only ~9 of double's 16. The Encke /
// Battin form (Battin 1999, "An Introduction to the Mathematics and Methods of
// Astrodynamics", section 8.4) rewrites it without the subtraction:
//     q = x.(2R + x)/|R|^2,   f(q) = (1+q)^(3/2) - 1 = q (3 + 3q + q^2)/(1 + (1+q)^(3/2)),
//     a(x) = -GM [ x - f(q) R ] / |R + x|^3,
// which is exact to round-off for any |x|/|R| (tested at 1e-7).
//
// GM is that of the star alone: the star's own pull towards the body (the indirect
// term) is the same for every particle and is absorbed in the reference orbit, whose
// gravitational parameter is G (M_s + M_p) (see make_reference_orbit).
#include <Eigen/Core>
#include <memory>

#include "core/kepler.hpp"
#include "dem/engine/particles.hpp"
#include "dem/engine/simulation.hpp"

namespace tidalfrag::dem {

// f(q) = (1+q)^(3/2) - 1 without cancellation for small q (Battin's f function).
double encke_f(double q);

// -GM [ (R+x)/|R+x|^3 - R/|R|^3 ] via the Encke form.
Eigen::Vector3d differential_point_mass_acceleration(double gm, const Eigen::Vector3d& reference,
                                                     const Eigen::Vector3d& offset);

// Tidal potential whose gradient gives the acceleration above:
//   phi(x) = -GM/|R+x| + GM/|R| - GM R.x/|R|^3,
// written so the first-order terms cancel analytically (phi = O(|x|^2 / |R|^3)).
double differential_point_mass_potential(double gm, const Eigen::Vector3d& reference,
                                         const Eigen::Vector3d& offset);

// Reference orbit of the aggregate's centre of mass: two-body relative motion with
// G (M_s + M_p), periastron along +x at t = 0.
KeplerOrbit make_reference_orbit(double star_mass, double body_mass, double periastron_distance,
                                  double eccentricity);

// Default flyby start: the distance where the peak tidal acceleration on the surface,
// 2 G M_s R_p / d^3, is `fraction` of the surface gravity G M_p / R_p^2
// (1%), i.e. d = (2 M_s R_p^3 / (fraction M_p))^(1/3).
double tidal_onset_distance(double star_mass, double body_mass, double body_radius,
                            double fraction = 0.01);

// The stellar tide as an ExternalField (effect `stellar_tide`). Simulation time t is
// seconds since periastron of the reference orbit.
class StellarTide : public ExternalField {
 public:
  // `threads`: OpenMP threads for the per-particle loop (the engine's own count).
  StellarTide(double star_mass, KeplerOrbit reference_orbit, int threads = 1);

  void add_accelerations(double t, const ParticleArrays& p, const std::uint32_t* ids, double* ax,
                         double* ay, double* az) const override;
  // Sum of m_i phi(x_i); with the reference orbit's kinetic terms this makes the
  // offset-frame energy whose rate is the (explicit) time dependence of the tide.
  double potential_energy(double t, const ParticleArrays& p) const override;
  void set_threads(int threads) const override { threads_ = std::max(1, threads); }

  const KeplerOrbit& reference_orbit() const { return orbit_; }
  double star_gm() const { return gm_; }

 private:
  double gm_;
  KeplerOrbit orbit_;
  mutable int threads_;  // how the loop runs, never what it computes (set_threads)
};

// Effect `planet`: a Jupiter-like planet on a circular orbit of radius a_J, used only
// in the escape criterion (paper, Methods "Ejection condition"): past d > a_J a
// fragment must still climb the planet's potential G M_J / a_J, so it escapes only
// if E' > G M_J / a_J, and v_inf = sqrt(2 (E' - G M_J / a_J)).
struct PlanetPotential {
  double mass = 0.0;             // kg; 0 = no planet
  double semi_major_axis = 0.0;  // m
  double escape_energy() const;  // G M_J / a_J, J/kg (0 without a planet)
};

}  // namespace tidalfrag::dem
