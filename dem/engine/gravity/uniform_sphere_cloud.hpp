#pragma once
// A random rubble-pile-like particle set for gravity tests and benchmarks: N sphere
// centres uniform in a ball of radius R, radii from dN/dr ~ r^-3 between r_min and
// radius_ratio * r_min (docs/model.md section 5), r_min set so the spheres' volume fills
// `packing_fraction` of the ball, and one material density so that the total mass is
// bulk_density * (4/3) pi R^3. Centres are not de-overlapped (gravity does not need a
// settled pile; overlaps exercise the softened kernel). Deterministic for a seed on
// every platform (mt19937_64 with an explicit double conversion).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/engine/gravity/gravity.hpp"

namespace tidalfrag::dem {

struct SphereCloudSpec {
  std::size_t count = 10000;
  double body_radius = 100.0;      // m
  double radius_ratio = 3.0;       // r_max / r_min
  double packing_fraction = 0.6;   // sum of sphere volumes / ball volume
  double bulk_density = 2000.0;    // kg/m^3
  std::uint64_t seed = 1;
};

struct SphereCloud {
  std::vector<double> x, y, z, mass, radius;
  GravitySources sources() const {
    return {x.size(), x.data(), y.data(), z.data(), mass.data(), radius.data()};
  }
};

SphereCloud make_uniform_sphere_cloud(const SphereCloudSpec& spec);

}  // namespace tidalfrag::dem
