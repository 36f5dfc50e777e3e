#pragma once
// Observing geometry of a light curve: Sun and observer directions seen from the body.
// 'Oumuamua's 2017 apparition from its heliocentric orbit and a low-precision Earth
// orbit, or a fixed phase angle (docs/scene_lightcurve.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/choice.hpp"

namespace tidalfrag::lightcurve {

// Julian date (TT ~ UTC here: the minute between them is far below what a light curve
// over days resolves) of a calendar date; Meeus, Astronomical Algorithms, ch. 7.
double julian_date(int year, int month, double day);
// Parses "YYYY-MM-DD", "YYYY-MM-DD.ddd" or "YYYY-MM-DDTHH:MM[:SS]"; throws
// std::invalid_argument on anything else.
double julian_date_from_string(const std::string& date);

// Heliocentric position of the Earth (AU, ecliptic and equinox J2000) from the
// low-precision solar coordinates of the Astronomical Almanac (section C, "Low
// precision formulas for the Sun": 0.01 deg in longitude, 1950-2050), with the
// general precession in longitude (50.29"/yr) removed to refer it to J2000.
Eigen::Vector3d earth_heliocentric(double jd);

// A heliocentric conic (any eccentricity) from perihelion elements referred to the
// ecliptic and equinox J2000.
struct HeliocentricOrbit {
  double perihelion_distance_au = 0.2559;
  double eccentricity = 1.2011;
  double inclination = 122.7 * 3.14159265358979323846 / 180.0;        // rad
  double ascending_node = 24.6 * 3.14159265358979323846 / 180.0;      // rad
  double argument_of_perihelion = 241.8 * 3.14159265358979323846 / 180.0;  // rad
  double perihelion_jd = 2458006.0;  // 2017-09-09.5
  double gravitational_parameter = 1.32712440018e20;  // G M_sun (m^3/s^2)
  Eigen::Vector3d position_au(double jd) const;
};

// 'Oumuamua's heliocentric orbit as given in docs/scene_lightcurve.md (q = 0.2559 AU,
// e = 1.2011, i = 122.7 deg, node 24.6 deg, peri 241.8 deg, perihelion 2017-09-09.5).
HeliocentricOrbit oumuamua_orbit();

struct ObservingGeometry {
  std::vector<double> time;          // s since the start of the span
  std::vector<double> julian_date;   // of each sample (0 for a fixed geometry)
  std::vector<Eigen::Vector3d> sun;       // unit vector body -> Sun (inertial frame)
  std::vector<Eigen::Vector3d> observer;  // unit vector body -> observer
  std::vector<double> heliocentric_distance;  // m (1 AU for a fixed geometry)
  std::vector<double> geocentric_distance;    // m (1 AU for a fixed geometry)
  std::vector<double> phase_angle;            // rad, Sun-body-observer angle
  std::size_t size() const { return time.size(); }
};

// Samples [start_jd, start_jd + duration] uniformly at `samples` >= 2 times, both ends
// included. With moving = false the Sun and observer stay at their start values.
ObservingGeometry orbit_geometry(const HeliocentricOrbit& orbit, double start_jd, double duration,
                                 std::size_t samples, bool moving = true);

// Fixed Sun along +x and the observer at phase angle `phase` in the x-y plane.
ObservingGeometry fixed_geometry(double phase, double duration, std::size_t samples);

// lightcurve.geometry.kind: 'Oumuamua's 2017 orbit (orbit_geometry) or a fixed phase
// angle (fixed_geometry).
enum class GeometryKind { oumuamua_2017, fixed };

}  // namespace tidalfrag::lightcurve

template <>
struct tidalfrag::ChoiceTable<tidalfrag::lightcurve::GeometryKind> {
  using G = lightcurve::GeometryKind;
  static constexpr std::pair<G, const char*> entries[] = {{G::oumuamua_2017, "oumuamua_2017"}, {G::fixed, "fixed"}};
};
