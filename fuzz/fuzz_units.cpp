// libFuzzer target: the quantity/unit parser ("3.5e8 m", "0.001 W/m/K", "m^-3").
// Contract: parse_quantity either returns a finite SI value or throws UnitError; it
// never returns inf or NaN (a scene value must be a real number) and never throws
// anything else. parse_quantity_as keeps the same contract for every dimension.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tidalfrag;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Quantity q = parse_quantity(text);
    if (!std::isfinite(q.value)) std::abort();  // must have been a UnitError
  } catch (const UnitError&) {
  }
  for (const Dimension& d : {dim::dimensionless, dim::length, dim::density, dim::angle,
                             dim::thermal_conductivity}) {
    try {
      if (!std::isfinite(parse_quantity_as(text, d))) std::abort();
    } catch (const UnitError&) {
    }
  }
  return 0;
}
