#include "dem/tidal_field.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/number_format.hpp"
#include "core/constants.hpp"

namespace tidalfrag::dem {

double encke_f(double q) {
  // (1+q)^3 - 1 = q (3 + 3q + q^2), divided by (1+q)^(3/2) + 1: no subtraction of
  // nearly equal numbers for |q| << 1 (Battin 1999, section 8.4).
  const double s = std::sqrt(1.0 + q);
  return q * (3.0 + q * (3.0 + q)) / (1.0 + (1.0 + q) * s);
}

Eigen::Vector3d differential_point_mass_acceleration(double gm, const Eigen::Vector3d& reference,
                                                     const Eigen::Vector3d& offset) {
  const double R2 = reference.squaredNorm();
  const double q = offset.dot(2.0 * reference + offset) / R2;
  const Eigen::Vector3d r = reference + offset;
  const double r2 = r.squaredNorm();
  const double inv_r3 = 1.0 / (r2 * std::sqrt(r2));
  return -gm * inv_r3 * (offset - encke_f(q) * reference);
}

double differential_point_mass_potential(double gm, const Eigen::Vector3d& reference,
                                         const Eigen::Vector3d& offset) {
  // With s = |R+x|/|R| = sqrt(1+q): 1 - 1/s - q/2 = -(s-1)^2 (s+2)/(2s) and
  // s - 1 = q/(1+s), so phi = GM/|R| [ |x|^2/(2|R|^2) - (q/(1+s))^2 (s+2)/(2s) ],
  // both terms second order in |x|/|R|.
  const double R2 = reference.squaredNorm();
  const double R = std::sqrt(R2);
  const double q = offset.dot(2.0 * reference + offset) / R2;
  const double s = std::sqrt(1.0 + q);
  const double d = q / (1.0 + s);
  return gm / R * (0.5 * offset.squaredNorm() / R2 - d * d * (s + 2.0) / (2.0 * s));
}

KeplerOrbit make_reference_orbit(double star_mass, double body_mass, double periastron_distance,
                                 double eccentricity) {
  if (!(star_mass > 0.0) || !(body_mass >= 0.0))
    throw std::invalid_argument("make_reference_orbit: star mass must be > 0 and body mass >= 0, got " +
                                readable_number(star_mass) + " and " + readable_number(body_mass) + " kg");
  return KeplerOrbit(constants::G * (star_mass + body_mass), periastron_distance, eccentricity);
}

double tidal_onset_distance(double star_mass, double body_mass, double body_radius,
                            double fraction) {
  if (!(star_mass > 0.0 && body_mass > 0.0 && body_radius > 0.0 && fraction > 0.0))
    throw std::invalid_argument(
        "tidal_onset_distance: star mass, body mass, body radius and fraction must all be > 0");
  return std::cbrt(2.0 * star_mass * body_radius * body_radius * body_radius /
                   (fraction * body_mass));
}

StellarTide::StellarTide(double star_mass, KeplerOrbit reference_orbit)
    : gm_(constants::G * star_mass), orbit_(reference_orbit) {
  if (!(star_mass > 0.0))
    throw std::invalid_argument("StellarTide: star mass must be > 0 kg, got " +
                                readable_number(star_mass));
}

void StellarTide::add_accelerations(double t, const ParticleArrays& p, const std::uint32_t* /*ids*/,
                                    double* ax, double* ay, double* az) const {
  const Eigen::Vector3d R = orbit_.state_at(t).position;
  const std::size_t n = p.size();
  // Serial on purpose: ~20 ns per particle is far below the contact cost, and an
  // OpenMP region here would spin against the engine's own threads.
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a =
        differential_point_mass_acceleration(gm_, R, Eigen::Vector3d(p.x[i], p.y[i], p.z[i]));
    ax[i] += a.x();
    ay[i] += a.y();
    az[i] += a.z();
  }
}

double StellarTide::potential_energy(double t, const ParticleArrays& p) const {
  const Eigen::Vector3d R = orbit_.state_at(t).position;
  double sum = 0.0;  // serial: a fixed summation order keeps it reproducible
  for (std::size_t i = 0; i < p.size(); ++i)
    sum += p.mass[i] *
           differential_point_mass_potential(gm_, R, Eigen::Vector3d(p.x[i], p.y[i], p.z[i]));
  return sum;
}

double PlanetPotential::escape_energy() const {
  if (mass <= 0.0) return 0.0;
  return constants::G * mass / semi_major_axis;
}

}  // namespace tidalfrag::dem
