#pragma once
// Quantities written with units in scene files ("3.5e8 m", "0.5 M_sun", "35 deg").
// A bare number means SI. Dimensions are checked against what the key expects.
#include <array>
#include <stdexcept>
#include <string>

#include "core/input_error.hpp"

namespace tidalfrag {

// Exponents of the base dimensions. Angle is tracked as its own pseudo-dimension so
// that "35 deg" cannot be fed to a key that expects a length.
struct Dimension {
  std::array<int, 7> exponent{};  // mass, length, time, temperature, current, amount, angle

  constexpr Dimension() = default;
  constexpr Dimension(int mass, int length, int time, int temperature = 0, int current = 0,
                      int amount = 0, int angle = 0)
      : exponent{mass, length, time, temperature, current, amount, angle} {}

  Dimension operator*(const Dimension& o) const;
  Dimension operator/(const Dimension& o) const;
  Dimension pow(int n) const;
  bool operator==(const Dimension& o) const { return exponent == o.exponent; }
  bool operator!=(const Dimension& o) const { return !(*this == o); }
  // Human-readable SI form, e.g. "kg m^-3"; "1" for dimensionless.
  std::string to_string() const;
  // Name of the SI unit a bare number is read in, e.g. "m", "kg/m^3".
  std::string si_unit() const;
};

namespace dim {
inline constexpr Dimension dimensionless{0, 0, 0};
inline constexpr Dimension mass{1, 0, 0};
inline constexpr Dimension length{0, 1, 0};
inline constexpr Dimension time{0, 0, 1};
inline constexpr Dimension temperature{0, 0, 0, 1};
inline constexpr Dimension angle{0, 0, 0, 0, 0, 0, 1};
inline constexpr Dimension velocity{0, 1, -1};
inline constexpr Dimension acceleration{0, 1, -2};
inline constexpr Dimension density{1, -3, 0};
inline constexpr Dimension number_density{0, -3, 0};
inline constexpr Dimension pressure{1, -1, -2};             // Pa
inline constexpr Dimension energy{1, 2, -2};                // J
inline constexpr Dimension power{1, 2, -3};                 // W
inline constexpr Dimension flux{1, 0, -3};                  // W/m^2
inline constexpr Dimension thermal_conductivity{1, 1, -3, -1};  // W/m/K
inline constexpr Dimension specific_heat{0, 2, -2, -1};     // J/kg/K
inline constexpr Dimension molar_energy{1, 2, -2, 0, 0, -1};  // J/mol
inline constexpr Dimension magnetic_field{1, 0, -2, 0, -1};  // T
inline constexpr Dimension stiffness{1, 0, -2};             // N/m
inline constexpr Dimension angular_velocity{0, 0, -1, 0, 0, 0, 1};  // rad/s
inline constexpr Dimension mass_rate{1, 0, -1};             // kg/s
}  // namespace dim

struct Quantity {
  double value = 0.0;  // SI
  Dimension dimension;
};

class UnitError : public InputError {
 public:
  using InputError::InputError;
};

// Parses "<number> [unit expression]". Unit expressions combine known units with
// '/', '*', ' ' and integer powers '^n' (e.g. "W/m/K", "kg/m^3", "m^-3", "km/s").
Quantity parse_quantity(const std::string& text);

// Parses and checks the dimension; throws UnitError naming what was expected.
double parse_quantity_as(const std::string& text, const Dimension& expected);

// Known unit symbols, for help text.
std::string known_units_help();

}  // namespace tidalfrag
