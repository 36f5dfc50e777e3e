#include "dynamics/outgassing_physics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"

namespace tidalfrag::dynamics {

namespace c = tidalfrag::constants;

double sublimation_mass_flux(double distance, const SublimationParameters& p) {
  if (!(distance > 0.0)) throw std::invalid_argument("sublimation_mass_flux: distance must be > 0");
  const double x = c::AU / distance;
  const double T = p.sublimation_temperature;
  const double absorbed = (1.0 - p.albedo) * p.flux_1AU * x * x;
  const double radiated = p.emissivity * c::sigma_SB * T * T * T * T;
  const double energy_per_molecule = p.enthalpy / c::N_A + p.heat_capacity_ratio * c::k_B * T;
  const double molecule_mass = p.molar_mass / c::N_A;
  return std::max(0.0, absorbed - radiated) / energy_per_molecule * molecule_mass;
}

double maximum_production_rate(double distance, double effective_area,
                               const SublimationParameters& p) {
  return sublimation_mass_flux(distance, p) * effective_area;
}

double nongravitational_acceleration(double distance, const ThrustModel& m) {
  const double x = c::AU / distance;
  return m.acceleration_1AU * x * x;
}

double required_production_rate(double mass, double distance, const ThrustModel& m) {
  return mass * nongravitational_acceleration(distance, m) / (m.efficiency * m.thermal_speed);
}

double ellipsoid_mass(double a, double b, double cc, double density) {
  return 4.0 / 3.0 * c::pi * a * b * cc * density;
}

double ice_inventory(double dry_depth, double reached_depth, double area, double density,
                     double ice_mass_fraction) {
  return ice_mass_fraction * density * area * std::max(0.0, reached_depth - dry_depth);
}

}  // namespace tidalfrag::dynamics
