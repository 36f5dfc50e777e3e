#include "dem/engine/gravity/uniform_sphere_cloud.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "core/constants.hpp"

namespace tidalfrag::dem {

SphereCloud make_uniform_sphere_cloud(const SphereCloudSpec& spec) {
  if (spec.count == 0 || !(spec.body_radius > 0.0) || !(spec.radius_ratio >= 1.0) ||
      !(spec.packing_fraction > 0.0 && spec.packing_fraction < 1.0) || !(spec.bulk_density > 0.0)) {
    throw std::invalid_argument(
        "make_uniform_sphere_cloud: need count > 0, body_radius > 0, radius_ratio >= 1, "
        "0 < packing_fraction < 1, bulk_density > 0 (got count " + std::to_string(spec.count) + ")");
  }
  std::mt19937_64 engine(spec.seed);
  const auto uniform = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };

  // Inverse CDF of dN/dr ~ r^-3 on [1, ratio] (in units of r_min).
  const double top = std::pow(spec.radius_ratio, -2.0);
  SphereCloud cloud;
  const std::size_t n = spec.count;
  cloud.x.resize(n); cloud.y.resize(n); cloud.z.resize(n);
  cloud.mass.resize(n); cloud.radius.resize(n);
  double volume_in_rmin3 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 1.0 / std::sqrt(1.0 - uniform() * (1.0 - top));
    cloud.radius[i] = r;
    volume_in_rmin3 += r * r * r;
  }
  const double ball_volume = 4.0 / 3.0 * constants::pi * std::pow(spec.body_radius, 3);
  const double r_min = std::cbrt(spec.packing_fraction * ball_volume /
                                 (4.0 / 3.0 * constants::pi * volume_in_rmin3));
  const double material_density = spec.bulk_density / spec.packing_fraction;
  for (std::size_t i = 0; i < n; ++i) {
    cloud.radius[i] *= r_min;
    cloud.mass[i] = material_density * 4.0 / 3.0 * constants::pi * std::pow(cloud.radius[i], 3);
    // Rejection sampling of the unit ball, scaled so each sphere lies inside R.
    double px, py, pz;
    do {
      px = 2.0 * uniform() - 1.0;
      py = 2.0 * uniform() - 1.0;
      pz = 2.0 * uniform() - 1.0;
    } while (px * px + py * py + pz * pz > 1.0);
    const double reach = spec.body_radius - cloud.radius[i];
    cloud.x[i] = reach * px;
    cloud.y[i] = reach * py;
    cloud.z[i] = reach * pz;
  }
  return cloud;
}

}  // namespace tidalfrag::dem
