#pragma once
// A triaxial ellipsoid as a convex facet mesh and its disc-integrated brightness.
// Each facet scatters with a mix of Lommel-Seeliger and Lambert laws,
//   S(mu0, mu) = (1 - w) mu0 mu / (mu0 + mu) + w mu0 mu
// (Kaasalainen, Torppa & Muinonen 2001, Icarus 153, 37, eq. 4 write the same mix as
// mu mu0 (1/(mu + mu0) + c)), or the "geometric" law S = mu that makes a lit and seen
// facet count by its projected area. mu0 = n . sun, mu = n . observer; a facet
// contributes only when both are positive: on a convex body that is the whole of
// shadowing and hiding.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/choice.hpp"

namespace tidalfrag::lightcurve {

enum class ScatteringLaw { mixed, geometric };

struct Scattering {
  ScatteringLaw law = ScatteringLaw::mixed;
  double lambert_weight = 0.1;  // w in [0, 1]: 0 pure Lommel-Seeliger, 1 pure Lambert
};

class EllipsoidMesh {
 public:
  // Semi-axes a, b, c along the body x, y, z axes; `longitudes` (>= 4, a multiple of 4
  // keeps the x and y silhouettes on mesh meridians) by `latitudes` (>= 2) bands of
  // triangles with vertices on the surface.
  EllipsoidMesh(double a, double b, double c, int longitudes, int latitudes);

  std::size_t facets() const { return area_.size(); }
  double total_area() const;
  double a() const { return a_; }
  double b() const { return b_; }
  double c() const { return c_; }

  // Sum over facets of area * S(mu0, mu) for unit Sun and observer directions in the
  // body frame (m^2).
  double brightness(const Eigen::Vector3d& sun, const Eigen::Vector3d& observer,
                    const Scattering& scattering) const;

  // Outward unit normals and areas (for tests).
  Eigen::Vector3d normal(std::size_t i) const { return {nx_[i], ny_[i], nz_[i]}; }
  double area(std::size_t i) const { return area_[i]; }

 private:
  double a_, b_, c_;
  std::vector<double> nx_, ny_, nz_, area_;
};

// Reduced magnitude (r = Delta = 1 AU) of a brightness up to the albedo's constant:
// the zero point is the cross-section of the equal-volume sphere, m = -2.5 log10(F / (pi r_v^2)).
double reduced_magnitude(double brightness, double volume_radius);

// Disc-integrated phase functions of a sphere, normalised to 1 at zero phase:
// Lambert, [sin a + (pi - a) cos a] / pi; Lommel-Seeliger,
// 1 - sin(a/2) tan(a/2) ln(cot(a/4)) (e.g. Muinonen & Lumme 2015, A&A 584, A23).
double lambert_sphere_phase_function(double phase);
double lommel_seeliger_sphere_phase_function(double phase);

}  // namespace tidalfrag::lightcurve

template <>
struct tidalfrag::ChoiceTable<tidalfrag::lightcurve::ScatteringLaw> {
  using L = lightcurve::ScatteringLaw;
  static constexpr std::pair<L, const char*> entries[] = {{L::mixed, "mixed"}, {L::geometric, "geometric"}};
};
