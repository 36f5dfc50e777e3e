#pragma once
// Vector helpers shared by the contact pieces (dem/engine/contact/*.hpp).
#include <cmath>

namespace tidalfrag::dem::contact {

inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

inline double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Rotates a stored tangent-plane vector into the current tangent plane (normal n) at
// unchanged length, so a spring stretched in the old contact frame keeps its energy
// when the pair rolls or rotates as a whole.
// Written without branches (selects only) so that batch loops over pairs vectorise;
// a zero vector stays zero.
inline void rotate_into_plane(double v[3], const double n[3]) {
  const double old2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  v[0] -= vn * n[0];
  v[1] -= vn * n[1];
  v[2] -= vn * n[2];
  const double new2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double s = new2 > 0.0 ? std::sqrt(old2 / new2) : 1.0;
  v[0] *= s;
  v[1] *= s;
  v[2] *= s;
}

}  // namespace tidalfrag::dem::contact
