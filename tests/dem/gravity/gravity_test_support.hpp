#pragma once
// Shared by the direct and tree gravity tests: evaluate a solver on a sphere cloud.
#include <vector>

#include "dem/gravity/gravity.hpp"
#include "dem/gravity/uniform_sphere_cloud.hpp"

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

}  // namespace tidalfrag::dem::testing
