#pragma once
// Rigid-body analysis of a group of spheres: inertia (with each sphere's own
// 0.4 m r^2), equivalent-ellipsoid axes, spin, and the rotation state of
// Scheeres et al. (2000) used in the paper's Methods "Rotation state".
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace tidalfrag {

struct SphereSample {
  double mass = 0.0;
  double radius = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();  // angular velocity of the sphere, rad/s
};

struct RigidBodyProperties {
  double mass = 0.0;
  std::size_t count = 0;
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();       // of the centre of mass
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();        // about the centre of mass
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  // A <= B <= C
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();  // columns match moments
  // Equivalent uniform ellipsoid: a = sqrt(5 (B + C - A) / (2 M)), etc.; a >= b >= c.
  double a = 0.0, b = 0.0, c = 0.0;
  double bulk_density = 0.0;                                // M / (4/3 pi a b c)
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // about the CoM, incl. sphere spins
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // I^-1 L
  double rotational_energy = 0.0;                           // T_rot = 1/2 omega . L
  double dynamic_inertia = 0.0;                             // I_D = |L|^2 / (2 T_rot)
  double effective_spin_rate = 0.0;                         // omega_e = 2 T_rot / |L|
  double effective_spin_period = 0.0;                       // 2 pi / omega_e; inf at rest
  double rotation_index = 0.0;                              // lambda in [-1, 1]
};

RigidBodyProperties analyse_rigid_body(const std::vector<SphereSample>& spheres);

// lambda = (I_D - I_y)/(I_z - I_y) if I_D >= I_y else (I_D - I_y)/(I_y - I_x),
// with I_x <= I_y <= I_z the principal moments.
double rotation_index(double dynamic_inertia, double I_x, double I_y, double I_z);

}  // namespace tidalfrag
