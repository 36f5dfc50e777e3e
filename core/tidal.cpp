#include "core/tidal.hpp"

#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"

namespace tidalfrag::tidal {

using constants::G;
using constants::pi;

double roche_limit(double star_mass, double body_density) {
  return 1.05 * std::cbrt(star_mass / body_density);
}

double friction_term(double friction_angle) {
  const double s = std::sin(friction_angle);
  return 2.0 * s / (std::sqrt(3.0) * (3.0 - s));
}

double strength_limit(double star_mass, double body_density, double body_radius,
                      double friction_angle, double cohesion) {
  const double cohesion_term =
      5.0 * cohesion / (4.0 * pi * G * body_radius * body_radius * body_density * body_density);
  return std::cbrt(std::sqrt(3.0) / (4.0 * pi)) /
         std::cbrt(cohesion_term + friction_term(friction_angle)) *
         std::cbrt(star_mass / body_density);
}

double disruption_limit(double star_mass, double body_density, double body_radius,
                        double friction_angle, double cohesion, double transition_radius) {
  return body_radius >= transition_radius
             ? roche_limit(star_mass, body_density)
             : strength_limit(star_mass, body_density, body_radius, friction_angle, cohesion);
}

double cohesion_to_survive(double star_mass, double body_density, double body_radius,
                           double friction_angle, double periastron_distance) {
  // Solve d_str(C) = d_p for C.
  const double d3 = periastron_distance * periastron_distance * periastron_distance;
  const double bracket =
      std::sqrt(3.0) * star_mass / (4.0 * pi * body_density * d3) - friction_term(friction_angle);
  const double c = 4.0 * pi * G * body_radius * body_radius * body_density * body_density / 5.0 * bracket;
  return c > 0.0 ? c : 0.0;
}

double periastron_speed(double star_mass, double periastron_distance, double eccentricity) {
  return std::sqrt((1.0 + eccentricity) * G * star_mass / periastron_distance);
}

double orbital_energy(double star_mass, double periastron_distance, double eccentricity) {
  return -G * star_mass * (1.0 - eccentricity) / (2.0 * periastron_distance);
}

double tidal_spin_rate(double star_mass, double periastron_distance, double eccentricity, double f) {
  return f * periastron_speed(star_mass, periastron_distance, eccentricity) / periastron_distance;
}

double energy_change_fraction(double body_radius, double periastron_distance, double eccentricity,
                              double f) {
  return (1.0 + 2.0 * f) / (1.0 - eccentricity) * body_radius / periastron_distance;
}

double critical_one_minus_e(double body_radius, double periastron_distance, double f,
                            double planet_mass, double planet_semi_major_axis, double star_mass,
                            double initial_semi_major_axis) {
  double reduction = 1.0;
  if (planet_mass > 0.0) {
    if (!(planet_semi_major_axis > 0.0 && star_mass > 0.0))
      throw std::invalid_argument("critical_one_minus_e: a planet needs its semi-major axis and the star mass");
    reduction += 2.0 * planet_mass * initial_semi_major_axis / (star_mass * planet_semi_major_axis);
  }
  return (1.0 + 2.0 * f) / reduction * body_radius / periastron_distance;
}

bool fragments_can_escape(double body_radius, double periastron_distance, double eccentricity,
                          double f, double planet_mass, double planet_semi_major_axis,
                          double star_mass) {
  const double one_minus_e = 1.0 - eccentricity;
  if (one_minus_e <= 0.0) return true;  // parabolic or hyperbolic already
  const double a0 = periastron_distance / one_minus_e;
  return one_minus_e <= critical_one_minus_e(body_radius, periastron_distance, f, planet_mass,
                                             planet_semi_major_axis, star_mass, a0);
}

double retention_radius(double star_mass, double periastron_distance, double planet_mass,
                        double planet_semi_major_axis, double f) {
  return 2.0 / (1.0 + 2.0 * f) * planet_mass / star_mass * periastron_distance *
         periastron_distance / planet_semi_major_axis;
}

double tumbling_damping_time(double spin_period, double mean_diameter, double C_d) {
  const double P_hours = spin_period / constants::hour;
  const double D_km = mean_diameter / 1e3;
  return P_hours * P_hours * P_hours / (C_d * C_d * C_d * D_km * D_km) * constants::Gyr;
}

MassBudget mass_budget(double iso_number_density, double star_number_density, double iso_mass) {
  MassBudget b;
  b.ejected_per_star = iso_number_density / star_number_density;
  b.ejected_mass = b.ejected_per_star * iso_mass;
  return b;
}

}  // namespace tidalfrag::tidal
