#include "thermal/sublimation_cooling.hpp"

#include <cmath>

#include "core/constants.hpp"

namespace tidalfrag::thermal {

double SublimationCooling::mass_flux(double T) const {
  if (!(T > 0.0)) return 0.0;
  const double pv = pressure_prefactor * std::exp(-pressure_temperature / T);
  return ice_fraction * pv *
         std::sqrt(molecular_mass / (2.0 * constants::pi * constants::k_B * T));
}

double SublimationCooling::flux(double T) const { return latent_heat * mass_flux(T); }

double SublimationCooling::derivative(double T) const {
  if (!(T > 0.0)) return 0.0;
  // d ln Z / dT = T_0/T^2 - 1/(2T)
  return flux(T) * (pressure_temperature / (T * T) - 0.5 / T);
}

}  // namespace tidalfrag::thermal
