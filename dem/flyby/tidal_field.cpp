#include "dem/flyby/tidal_field.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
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

namespace {

// The tide's acceleration a = -GM/|R+x|^3 (x - f(q) R), q = x.(2R+x)/|R|^2 (Encke), on
// scalars: the one form behind differential_point_mass_acceleration and the particle
// loop of StellarTide, which vectorises because this inlines.
inline void tide_acceleration(double gm, double Rx, double Ry, double Rz, double inv_R2, double ox, double oy,
                              double oz, double& ax, double& ay, double& az) {
  const double q = (ox * (2.0 * Rx + ox) + oy * (2.0 * Ry + oy) + oz * (2.0 * Rz + oz)) * inv_R2;
  const double rx = Rx + ox, ry = Ry + oy, rz = Rz + oz;
  const double r2 = rx * rx + ry * ry + rz * rz;
  const double f = encke_f(q);
  const double c = -gm / (r2 * std::sqrt(r2));
  ax = c * (ox - f * Rx);
  ay = c * (oy - f * Ry);
  az = c * (oz - f * Rz);
}

}  // namespace

Eigen::Vector3d differential_point_mass_acceleration(double gm, const Eigen::Vector3d& reference,
                                                     const Eigen::Vector3d& offset) {
  Eigen::Vector3d a;
  tide_acceleration(gm, reference.x(), reference.y(), reference.z(), 1.0 / reference.squaredNorm(), offset.x(),
                    offset.y(), offset.z(), a.x(), a.y(), a.z());
  return a;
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

StellarTide::StellarTide(double star_mass, KeplerOrbit reference_orbit, int threads)
    : gm_(constants::G * star_mass), orbit_(reference_orbit), threads_(std::max(1, threads)) {
  if (!(star_mass > 0.0))
    throw std::invalid_argument("StellarTide: star mass must be > 0 kg, got " +
                                readable_number(star_mass));
}

namespace {

// tide_acceleration added for particles [begin, end).
void add_tide_range(double gm, double Rx, double Ry, double Rz, double inv_R2, const double* __restrict x,
                    const double* __restrict y, const double* __restrict z, double* __restrict ax,
                    double* __restrict ay, double* __restrict az, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    double dx, dy, dz;
    tide_acceleration(gm, Rx, Ry, Rz, inv_R2, x[i], y[i], z[i], dx, dy, dz);
    ax[i] += dx;
    ay[i] += dy;
    az[i] += dz;
  }
}

}  // namespace

void StellarTide::add_accelerations(double t, const ParticleArrays& p, const std::uint32_t* /*ids*/,
                                    double* ax, double* ay, double* az) const {
  // Vectorised and on the engine's threads: serial, its two square roots and divisions
  // per particle were 4.5% of the samples of an N = 20,000 flyby, on one thread while
  // the other waited. Particles are independent, so the thread count changes no bit.
  const Eigen::Vector3d R = orbit_.state_at(t).position;
  const double inv_R2 = 1.0 / R.squaredNorm();
  const std::size_t n = p.size();
  const int threads = n > 4096 ? threads_ : 1;
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const auto t_id = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    add_tide_range(gm_, R.x(), R.y(), R.z(), inv_R2, p.x.data(), p.y.data(), p.z.data(), ax, ay, az,
                   n * t_id / nt, n * (t_id + 1) / nt);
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
