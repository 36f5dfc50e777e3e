#pragma once
// Effect `latent_heat`: a free ice surface loses L_s Z(T) W/m^2, with the
// Hertz-Knudsen mass flux Z = p_v(T) sqrt(m / (2 pi k_B T)) and the Clausius-Clapeyron
// vapour pressure p_v = p_0 exp(-T_0 / T) (H2O: p_0 = 3.56e12 Pa, T_0 = 6141.667 K,
// Fanale & Salvail 1984). Assumes ice stays exposed: an upper bound on the cooling.
namespace tidalfrag::thermal {

struct SublimationCooling {
  double latent_heat = 2.83e6;              // J/kg (H2O, ~51 kJ/mol)
  double pressure_prefactor = 3.56e12;      // Pa
  double pressure_temperature = 6141.667;   // K
  double molecular_mass = 2.99e-26;         // kg (H2O)
  double ice_fraction = 1.0;                // fraction of the surface that is ice

  // Cooling flux (W/m^2) and its temperature derivative.
  double flux(double T) const;
  double derivative(double T) const;
  // Mass loss rate per area (kg m^-2 s^-1).
  double mass_flux(double T) const;
};

}  // namespace tidalfrag::thermal
