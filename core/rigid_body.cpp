#include "core/rigid_body.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/constants.hpp"

namespace tidalfrag {

double rotation_index(double I_D, double I_x, double I_y, double I_z) {
  // Scheeres et al. (2000) via the paper's Methods "Rotation state"; degenerate
  // moments (I_y == I_z or I_x == I_y) mean the branch is a principal-axis state.
  double lambda;
  if (I_D >= I_y) {
    const double span = I_z - I_y;
    lambda = span > 0 ? (I_D - I_y) / span : 1.0;
  } else {
    const double span = I_y - I_x;
    lambda = span > 0 ? (I_D - I_y) / span : -1.0;
  }
  return std::clamp(lambda, -1.0, 1.0);
}

RigidBodyProperties analyse_rigid_body(const std::vector<SphereSample>& spheres) {
  RigidBodyProperties p;
  p.count = spheres.size();
  if (spheres.empty()) throw std::invalid_argument("analyse_rigid_body: no spheres");
  for (const auto& s : spheres) {
    p.mass += s.mass;
    p.centre_of_mass += s.mass * s.position;
    p.velocity += s.mass * s.velocity;
  }
  if (!(p.mass > 0)) throw std::invalid_argument("analyse_rigid_body: total mass must be positive");
  p.centre_of_mass /= p.mass;
  p.velocity /= p.mass;

  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  for (const auto& s : spheres) {
    const Eigen::Vector3d r = s.position - p.centre_of_mass;
    const Eigen::Vector3d v = s.velocity - p.velocity;
    const double own = 0.4 * s.mass * s.radius * s.radius;  // uniform sphere
    I += s.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    I.diagonal().array() += own;
    L += s.mass * r.cross(v) + own * s.spin;
  }
  p.inertia = I;
  p.angular_momentum = L;

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  p.principal_moments = eig.eigenvalues();  // ascending: A <= B <= C
  p.principal_axes = eig.eigenvectors();
  const double A = p.principal_moments[0], B = p.principal_moments[1], C = p.principal_moments[2];
  auto axis = [&](double x) { return std::sqrt(std::max(0.0, 5.0 * x / (2.0 * p.mass))); };
  // Uniform ellipsoid: A = M (b^2 + c^2)/5 etc., so a^2 = 5 (B + C - A)/(2M).
  p.a = axis(B + C - A);
  p.b = axis(A + C - B);
  p.c = axis(A + B - C);
  const double volume = 4.0 / 3.0 * constants::pi * p.a * p.b * p.c;
  p.bulk_density = volume > 0 ? p.mass / volume : std::numeric_limits<double>::infinity();

  const double Lmag = L.norm();
  if (Lmag > 0 && C > 0) {
    p.angular_velocity = I.fullPivLu().solve(L);
    p.rotational_energy = 0.5 * p.angular_velocity.dot(L);
  }
  if (p.rotational_energy > 0) {
    // Scheeres et al. (2000): I_D = |L|^2/(2 T_rot), omega_e = 2 T_rot/|L|.
    p.dynamic_inertia = Lmag * Lmag / (2.0 * p.rotational_energy);
    p.effective_spin_rate = 2.0 * p.rotational_energy / Lmag;
    p.effective_spin_period = 2.0 * constants::pi / p.effective_spin_rate;
    p.rotation_index = rotation_index(p.dynamic_inertia, A, B, C);
  } else {
    p.dynamic_inertia = C;
    p.effective_spin_period = std::numeric_limits<double>::infinity();
    p.rotation_index = 1.0;
  }
  return p;
}

}  // namespace tidalfrag
