#pragma once
// Would this body look like 'Oumuamua? Light curves of a rotating ellipsoid for many
// isotropically drawn angular-momentum directions and rotation phases, their
// peak-to-peak amplitudes and dominant periods, and the fraction of draws that match
// the observed ~2.5 mag and ~8 h (docs/scene_lightcurve.md).
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "lightcurve/ellipsoid_mesh.hpp"
#include "lightcurve/geometry.hpp"
#include "lightcurve/periodogram.hpp"
#include "lightcurve/torque_free.hpp"

namespace tidalfrag::lightcurve {

// A body: semi-axes along its principal axes (a along the axis of smallest moment), its
// principal moments and its body-frame angular velocity (any scale of the moments).
struct BodyModel {
  std::string name;
  std::string source = "ideal";      // "ideal" or "dem"
  long long fragment_index = -1;     // row in dem.h5 fragments/, -1 for an idealised body
  double a = 1.0, b = 1.0, c = 1.0;  // m (any unit for an idealised body)
  Eigen::Vector3d moments = Eigen::Vector3d::Ones();  // I1 <= I2 <= I3
  Eigen::Vector3d omega = Eigen::Vector3d::UnitZ();   // rad/s, body frame
  // The rotation index asked for (ideal bodies); NaN: computed from moments and omega.
  // For an axisymmetric body in principal rotation the computed value is 0/0-ambiguous.
  double rotation_index = std::numeric_limits<double>::quiet_NaN();
};

// Uniform ellipsoid with semi-axes a >= b >= c, unit mass: I = (b^2+c^2, a^2+c^2, a^2+b^2)/5.
Eigen::Vector3d uniform_ellipsoid_moments(double a, double b, double c);

// An idealised body of axis ratios b/a, c/a (a = 1) in the rotation state of rotation
// index lambda (Scheeres et al. 2000; 1 short-axis, -1 long-axis principal rotation,
// 0 the separatrix or, for an axisymmetric body, rotation about an equatorial/transverse
// axis), spinning with effective spin period P_e = 2 pi I_D / |L|.
BodyModel ideal_body(const std::string& name, double b_over_a, double c_over_a, double rotation_index,
                     double spin_period);

struct ComparisonSettings {
  Scattering scattering;
  int mesh_longitudes = 32;
  int mesh_latitudes = 16;
  std::size_t draws = 1000;
  std::uint64_t seed = 1;
  double amplitude_threshold = 2.5;       // mag, peak to peak
  double period_min = 7.0 * constants::hour;       // s, dominant (double-peaked) period band
  double period_max = 9.0 * constants::hour;
  PeriodogramGrid grid{1.0 / (48.0 * constants::hour), 1.0 / constants::hour, 800};
  bool tumbling = true;  // false: principal rotation about the axis of largest moment, same |L|
  int threads = 1;
};

struct BodyResult {
  RotationMode mode = RotationMode::principal;
  double rotation_index = 0.0;
  double rotation_period = 0.0, precession_period = 0.0;  // s (P_psi, P_phi)
  std::vector<double> amplitude;        // per draw, mag peak to peak over the span
  std::vector<double> dominant_period;  // per draw, s: 2 / f of the highest periodogram peak
  double fraction_amplitude = 0.0;      // amplitude >= threshold
  double fraction_period = 0.0;         // dominant period in the band
  double fraction_match = 0.0;          // both
  double amplitude_p16 = 0.0, amplitude_p50 = 0.0, amplitude_p84 = 0.0, amplitude_max = 0.0;
  std::vector<double> example_curve;    // draw 0, reduced magnitude per sample
  std::vector<double> deepest_curve;    // the draw of largest amplitude
};

// Reduced-magnitude light curve of one orientation: the rotor gives the attitude at
// t0 + geometry.time[i].
std::vector<double> light_curve(const EllipsoidMesh& mesh, const TorqueFreeRotor& rotor, double t0,
                                const ObservingGeometry& geometry, const Scattering& scattering);

// Runs every draw for one body; `body_number` makes the draws independent of the
// order bodies are run in and of the thread count.
BodyResult compare_body(const BodyModel& body, const ObservingGeometry& geometry,
                        const ComparisonSettings& settings, std::uint64_t body_number);

// A uniformly distributed rotation (Shoemake 1992) from three uniforms in [0, 1).
Eigen::Matrix3d uniform_rotation(double u1, double u2, double u3);

}  // namespace tidalfrag::lightcurve
