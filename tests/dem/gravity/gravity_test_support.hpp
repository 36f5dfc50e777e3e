#pragma once
// Shared by the direct and tree gravity tests: evaluate a solver on a sphere cloud.
#include <cstdint>
#include <vector>

#include "dem/engine/gravity/gravity.hpp"
#include "dem/engine/gravity/uniform_sphere_cloud.hpp"

namespace tidalfrag::dem::testing {

struct Field {
  std::vector<double> x, y, z;
  explicit Field(std::size_t n) : x(n), y(n), z(n) {}
};

inline Field accelerations(GravitySolver& solver, const SphereCloud& cloud) {
  Field a(cloud.x.size());
  solver.accelerations(cloud.sources(), a.x.data(), a.y.data(), a.z.data());
  return a;
}

// The first n spheres of `cloud` plus a clump of 12 coincident spheres of different
// masses (equal Morton keys), evaluated in the given order and in a shuffled order
// with ids; returns how many accelerations differ in any bit once mapped back.
inline std::size_t differences_under_shuffle(GravitySolver& solver, const SphereCloud& cloud, std::size_t n) {
  SphereCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(cloud.x[i]); c.y.push_back(cloud.y[i]); c.z.push_back(cloud.z[i]);
    c.mass.push_back(cloud.mass[i]); c.radius.push_back(cloud.radius[i]);
  }
  for (int k = 0; k < 12; ++k) {
    c.x.push_back(7.0); c.y.push_back(-3.0); c.z.push_back(2.0);
    c.mass.push_back(1.0e5 * (1 + k)); c.radius.push_back(0.5);
  }
  const std::size_t m = c.x.size();
  std::vector<std::uint32_t> ids(m);  // shuffled slot k holds sphere ids[k]
  for (std::size_t k = 0; k < m; ++k) ids[k] = static_cast<std::uint32_t>((k * 7919 + 13) % m);
  SphereCloud s = c;
  for (std::size_t k = 0; k < m; ++k) {
    s.x[k] = c.x[ids[k]]; s.y[k] = c.y[ids[k]]; s.z[k] = c.z[ids[k]];
    s.mass[k] = c.mass[ids[k]]; s.radius[k] = c.radius[ids[k]];
  }
  std::vector<std::uint32_t> identity(m);
  for (std::size_t k = 0; k < m; ++k) identity[k] = static_cast<std::uint32_t>(k);
  GravitySources in_order = c.sources(), shuffled = s.sources();
  in_order.id = identity.data();
  shuffled.id = ids.data();
  Field a(m), b(m);
  solver.accelerations(in_order, a.x.data(), a.y.data(), a.z.data());
  solver.accelerations(shuffled, b.x.data(), b.y.data(), b.z.data());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t i = ids[k];
    differ += a.x[i] != b.x[k] || a.y[i] != b.y[k] || a.z[i] != b.z[k];
  }
  if (solver.potential_energy(in_order) != solver.potential_energy(shuffled)) ++differ;
  return differ;
}

}  // namespace tidalfrag::dem::testing
