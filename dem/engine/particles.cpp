#include "dem/engine/particles.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tidalfrag::dem {

void ParticleArrays::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius, &mass, &inertia})
    v->resize(n, 0.0);
}

void ParticleArrays::add_sphere(double px, double py, double pz, double r, double m) {
  const std::size_t n = size();
  resize(n + 1);
  x[n] = px;
  y[n] = py;
  z[n] = pz;
  radius[n] = r;
  mass[n] = m;
  inertia[n] = 0.4 * m * r * r;
}

void ParticleArrays::set_uniform_sphere_inertia() {
  for (std::size_t i = 0; i < size(); ++i) inertia[i] = 0.4 * mass[i] * radius[i] * radius[i];
}

void ParticleArrays::validate() const {
  const std::size_t n = x.size();
  const std::pair<const char*, const std::vector<double>*> arrays[] = {
      {"y", &y}, {"z", &z}, {"vx", &vx}, {"vy", &vy}, {"vz", &vz}, {"wx", &wx},
      {"wy", &wy}, {"wz", &wz}, {"radius", &radius}, {"mass", &mass}, {"inertia", &inertia}};
  for (const auto& [name, v] : arrays)
    if (v->size() != n)
      throw std::invalid_argument(std::string("ParticleArrays: array '") + name + "' has " +
                                  std::to_string(v->size()) + " entries, x has " +
                                  std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double values[] = {x[i], y[i], z[i], vx[i], vy[i], vz[i], wx[i], wy[i], wz[i]};
    for (double v : values)
      if (!std::isfinite(v))
        throw std::invalid_argument("ParticleArrays: particle " + std::to_string(i) +
                                    " has a non-finite position, velocity or spin");
    if (!(radius[i] > 0.0) || !(mass[i] > 0.0) || !(inertia[i] > 0.0) || !std::isfinite(mass[i]))
      throw std::invalid_argument("ParticleArrays: particle " + std::to_string(i) +
                                  " needs radius, mass and inertia > 0 (radius " +
                                  std::to_string(radius[i]) + " m, mass " +
                                  std::to_string(mass[i]) + " kg, inertia " +
                                  std::to_string(inertia[i]) + " kg m^2)");
  }
}

double ParticleArrays::total_mass() const {
  double m = 0.0;
  for (double v : mass) m += v;
  return m;
}

void ParticleArrays::centre_of_mass(double c[3]) const {
  c[0] = c[1] = c[2] = 0.0;
  const double m = total_mass();
  if (m == 0.0) return;
  for (std::size_t i = 0; i < size(); ++i) {
    c[0] += mass[i] * x[i];
    c[1] += mass[i] * y[i];
    c[2] += mass[i] * z[i];
  }
  for (int a = 0; a < 3; ++a) c[a] /= m;
}

void ParticleArrays::centre_of_mass_velocity(double v[3]) const {
  v[0] = v[1] = v[2] = 0.0;
  const double m = total_mass();
  if (m == 0.0) return;
  for (std::size_t i = 0; i < size(); ++i) {
    v[0] += mass[i] * vx[i];
    v[1] += mass[i] * vy[i];
    v[2] += mass[i] * vz[i];
  }
  for (int a = 0; a < 3; ++a) v[a] /= m;
}

void ParticleArrays::shift(const double c[3], const double v[3]) {
  for (std::size_t i = 0; i < size(); ++i) {
    x[i] -= c[0];
    y[i] -= c[1];
    z[i] -= c[2];
    vx[i] -= v[0];
    vy[i] -= v[1];
    vz[i] -= v[2];
  }
}

}  // namespace tidalfrag::dem
