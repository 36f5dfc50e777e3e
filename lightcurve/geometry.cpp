#include "lightcurve/geometry.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/kepler.hpp"

namespace tidalfrag::lightcurve {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kDay = constants::day;
constexpr double kAU = constants::AU;
}  // namespace

double julian_date(int year, int month, double day) {
  if (month <= 2) {
    year -= 1;
    month += 12;
  }
  const int a = year / 100;
  const int b = 2 - a + a / 4;  // Gregorian calendar
  return std::floor(365.25 * (year + 4716)) + std::floor(30.6001 * (month + 1)) + day + b - 1524.5;
}

double julian_date_from_string(const std::string& s) {
  int y = 0, m = 0, hh = 0, mm = 0;
  double d = 0.0, ss = 0.0;
  char tail = 0;
  auto bad = [&]() {
    return std::invalid_argument("date '" + s +
                                 "': expected YYYY-MM-DD, YYYY-MM-DD.ddd or YYYY-MM-DDTHH:MM[:SS]");
  };
  if (s.find('T') != std::string::npos) {
    int day = 0;
    const int n = std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%lf%c", &y, &m, &day, &hh, &mm, &ss, &tail);
    if (n != 5 && n != 6) throw bad();
    if (hh < 0 || hh > 23 || mm < 0 || mm > 59 || ss < 0 || ss >= 61) throw bad();
    d = day + (hh + (mm + ss / 60.0) / 60.0) / 24.0;
  } else {
    if (std::sscanf(s.c_str(), "%d-%d-%lf%c", &y, &m, &d, &tail) != 3) throw bad();
  }
  if (m < 1 || m > 12 || d < 1 || d >= 32 || y < 1600 || y > 2400) throw bad();
  return julian_date(y, m, d);
}

Eigen::Vector3d earth_heliocentric(double jd) {
  const double n = jd - 2451545.0;
  const double L = (280.460 + 0.9856474 * n) * kDeg;
  const double g = (357.528 + 0.9856003 * n) * kDeg;
  const double lambda_of_date = L + (1.915 * std::sin(g) + 0.020 * std::sin(2 * g)) * kDeg;
  const double R = 1.00014 - 0.01671 * std::cos(g) - 0.00014 * std::cos(2 * g);
  const double lambda = lambda_of_date - (50.29 / 3600.0) * kDeg * (n / 365.25);
  // The Sun seen from the Earth at (lambda, beta = 0): the Earth is at the opposite point.
  return {-R * std::cos(lambda), -R * std::sin(lambda), 0.0};
}

Eigen::Vector3d HeliocentricOrbit::position_au(double jd) const {
  const KeplerOrbit orbit(gravitational_parameter, perihelion_distance_au * kAU, eccentricity);
  const Eigen::Vector3d p = orbit.state_at((jd - perihelion_jd) * kDay).position / kAU;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(ascending_node, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(inclination, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(argument_of_perihelion, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  return R * p;
}

HeliocentricOrbit oumuamua_orbit() { return HeliocentricOrbit{}; }

ObservingGeometry orbit_geometry(const HeliocentricOrbit& orbit, double start_jd, double duration,
                                 std::size_t samples, bool moving) {
  if (samples < 2) throw std::invalid_argument("lightcurve geometry: need at least 2 samples");
  ObservingGeometry g;
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = duration * static_cast<double>(i) / static_cast<double>(samples - 1);
    const double jd = start_jd + (moving ? t / kDay : 0.0);
    const Eigen::Vector3d body = orbit.position_au(jd);
    const Eigen::Vector3d earth = earth_heliocentric(jd);
    const Eigen::Vector3d to_sun = -body, to_earth = earth - body;
    g.time.push_back(t);
    g.julian_date.push_back(start_jd + t / kDay);
    g.sun.push_back(to_sun.normalized());
    g.observer.push_back(to_earth.normalized());
    g.heliocentric_distance.push_back(to_sun.norm() * kAU);
    g.geocentric_distance.push_back(to_earth.norm() * kAU);
    g.phase_angle.push_back(std::acos(std::clamp(g.sun.back().dot(g.observer.back()), -1.0, 1.0)));
  }
  return g;
}

ObservingGeometry fixed_geometry(double phase, double duration, std::size_t samples) {
  if (samples < 2) throw std::invalid_argument("lightcurve geometry: need at least 2 samples");
  ObservingGeometry g;
  for (std::size_t i = 0; i < samples; ++i) {
    g.time.push_back(duration * static_cast<double>(i) / static_cast<double>(samples - 1));
    g.julian_date.push_back(0.0);
    g.sun.emplace_back(1.0, 0.0, 0.0);
    g.observer.emplace_back(std::cos(phase), std::sin(phase), 0.0);
    g.heliocentric_distance.push_back(kAU);
    g.geocentric_distance.push_back(kAU);
    g.phase_angle.push_back(phase);
  }
  return g;
}

}  // namespace tidalfrag::lightcurve
