#include "dem/flyby/initial_spin.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "core/constants.hpp"

namespace tidalfrag::dem {

std::optional<SpinVector> read_initial_spin(ConfigNode node) {
  if (!node.defined()) return std::nullopt;
  const bool has_vector = node.has("vector");
  const bool has_period = node.has("period") || node.has("axis");
  if (has_vector && has_period)
    node.fail("vector", "give either 'vector' or 'period' with 'axis', not both");
  // An empty map is no spin: a run without one writes `initial_spin: {}` into its
  // scene.resolved.yaml, which must read back as the same run. Any other key is caught
  // as unknown by the scene's used-key check.
  if (!has_vector && !has_period) return std::nullopt;
  SpinVector omega{0.0, 0.0, 0.0};
  if (has_vector) {
    const std::vector<double> v = node.quantity_list("vector", dim::angular_velocity);
    if (v.size() != 3) node.fail("vector", "needs 3 components, got " + std::to_string(v.size()));
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(v[k])) node.fail("vector", "components must be finite");
      omega[k] = v[k];
    }
    return omega;
  }
  const double period = node.quantity("period", dim::time, std::nullopt, Range::positive());
  const std::vector<double> axis = node.quantity_list("axis", dim::dimensionless);
  if (axis.size() != 3) node.fail("axis", "needs 3 components, got " + std::to_string(axis.size()));
  const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (!(norm > 0.0) || !std::isfinite(norm)) node.fail("axis", "must be a finite, non-zero vector");
  const double rate = 2.0 * constants::pi / period;
  for (int k = 0; k < 3; ++k) omega[k] = rate * axis[k] / norm;
  return omega;
}

void set_rigid_rotation(ParticleArrays& p, const SpinVector& w) {
  double c[3], v[3];
  p.centre_of_mass(c);
  p.centre_of_mass_velocity(v);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rx = p.x[i] - c[0], ry = p.y[i] - c[1], rz = p.z[i] - c[2];
    p.vx[i] = v[0] + w[1] * rz - w[2] * ry;
    p.vy[i] = v[1] + w[2] * rx - w[0] * rz;
    p.vz[i] = v[2] + w[0] * ry - w[1] * rx;
    p.wx[i] = w[0];
    p.wy[i] = w[1];
    p.wz[i] = w[2];
  }
}

}  // namespace tidalfrag::dem
