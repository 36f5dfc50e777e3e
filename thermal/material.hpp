#pragma once
// Bulk thermal properties of the surface layer. Defaults are the paper's
// (Methods "Thermal modelling", after Fitzsimmons et al. 2018): Bond albedo 0.01,
// emissivity 0.95, k = 0.001 W/m/K, rho = 1000 kg/m^3, c = 550 J/kg/K.
#include <string>

namespace tidalfrag::thermal {

struct ThermalMaterial {
  double albedo = 0.01;          // Bond albedo A
  double emissivity = 0.95;      // bolometric emissivity eps
  double conductivity = 1e-3;    // k0, W/m/K
  double density = 1000.0;       // kg/m^3
  double heat_capacity = 550.0;  // J/kg/K

  double volumetric_heat_capacity() const { return density * heat_capacity; }
  double diffusivity() const { return conductivity / (density * heat_capacity); }
  // sqrt(k rho c), J m^-2 K^-1 s^-1/2.
  double thermal_inertia() const;
  // Throws std::invalid_argument naming the offending property and its allowed range.
  void validate() const;
};

// Effect `conductivity_T`: k(T) = k0 (1 + chi (T/T_ref)^3), the radiative
// contribution across pores (e.g. Gundlach & Blum 2012). chi = 0 is constant k.
struct ConductivityLaw {
  double k0 = 1e-3;
  double chi = 0.0;
  double reference_temperature = 100.0;  // K

  double operator()(double T) const {
    const double x = T / reference_temperature;
    return k0 * (1.0 + chi * x * x * x);
  }
  double derivative(double T) const {
    const double x = T / reference_temperature;
    return k0 * chi * 3.0 * x * x / reference_temperature;
  }
};

}  // namespace tidalfrag::thermal
