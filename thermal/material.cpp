#include "thermal/material.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tidalfrag::thermal {

double ThermalMaterial::thermal_inertia() const {
  return std::sqrt(conductivity * density * heat_capacity);
}

void ThermalMaterial::validate() const {
  auto bad = [](const char* what, double v, const char* allowed) {
    std::ostringstream m;
    m << "thermal material: " << what << " = " << v << " is not allowed; it must be " << allowed;
    throw std::invalid_argument(m.str());
  };
  if (!(albedo >= 0.0 && albedo < 1.0)) bad("albedo", albedo, "in [0, 1)");
  if (!(emissivity >= 0.0 && emissivity <= 1.0)) bad("emissivity", emissivity, "in [0, 1]");
  if (!(conductivity > 0.0) || !std::isfinite(conductivity))
    bad("conductivity", conductivity, "> 0 W/m/K");
  if (!(density > 0.0) || !std::isfinite(density)) bad("density", density, "> 0 kg/m^3");
  if (!(heat_capacity > 0.0) || !std::isfinite(heat_capacity))
    bad("heat_capacity", heat_capacity, "> 0 J/kg/K");
}

}  // namespace tidalfrag::thermal
