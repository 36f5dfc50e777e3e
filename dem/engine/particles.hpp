#pragma once
// Structure-of-arrays storage of a rubble pile of spheres (docs/model.md sections 3-7).
// Hot loops read one coordinate array at a time; everything is SI.
#include <cstddef>
#include <vector>

namespace tidalfrag::dem {

struct ParticleArrays {
  std::vector<double> x, y, z;     // position (m)
  std::vector<double> vx, vy, vz;  // velocity (m/s)
  std::vector<double> wx, wy, wz;  // spin (rad/s)
  std::vector<double> radius;      // m
  std::vector<double> mass;        // kg
  std::vector<double> inertia;     // kg m^2, 0.4 m r^2 for a uniform sphere

  std::size_t size() const { return x.size(); }
  // Resizes every array; new entries are zero.
  void resize(std::size_t n);
  // Appends a sphere at rest with inertia 0.4 m r^2.
  void add_sphere(double px, double py, double pz, double r, double m);
  // Sets inertia = 0.4 m r^2 for every particle.
  void set_uniform_sphere_inertia();
  // Throws std::invalid_argument naming the first array whose length differs from x,
  // or the first particle with radius <= 0, mass <= 0, inertia <= 0 or a non-finite value.
  void validate() const;

  double total_mass() const;
  // Mass-weighted centre and velocity (zero for an empty set).
  void centre_of_mass(double c[3]) const;
  void centre_of_mass_velocity(double v[3]) const;
  // Shifts positions by -c and velocities by -v (frame change).
  void shift(const double c[3], const double v[3]);
};

}  // namespace tidalfrag::dem
