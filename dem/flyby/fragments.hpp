#pragma once
// Fragments of a disrupted rubble pile and their statistics (docs/model.md section 7;
// paper, Methods "Ejection condition" and "Rotation state").
//
// A fragment is a connected group of touching particles: friends-of-friends with the
// link |x_i - x_j| <= (1 + link_fraction) (r_i + r_j), found in O(N) on a hashed
// cell grid with union-find. Optionally, groups that are gravitationally bound to
// each other (two-body energy < 0 and closer than their joint Hill radius) are merged
// into one fragment, as the paper counts a loosely bound pair as one body.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "core/kepler.hpp"
#include "core/rigid_body.hpp"
#include "dem/engine/particles.hpp"
#include "dem/flyby/tidal_field.hpp"

namespace tidalfrag::dem {

struct FragmentOptions {
  double link_fraction = 0.02;  // gap allowed between "touching" spheres, of r_i + r_j
  bool merge_bound = false;     // merge mutually bound groups
  double G = constants::G;
};

// Fragment id of every particle, 0 .. n_groups-1, numbered by first particle index.
std::vector<std::int64_t> touching_groups(const ParticleArrays& p, double link_fraction);

// Merges bound groups in place (labels stay 0 .. n-1, numbered by first particle);
// `star_gm` and `distance` set the Hill radius R (m_1 + m_2)/(3 M_s))^(1/3) (star_gm
// = 0: no Hill limit). Returns the number of merges.
std::size_t merge_bound_groups(const ParticleArrays& p, std::vector<std::int64_t>& labels,
                               double G, double star_gm, double distance);

// Reference state the fragments' heliocentric orbits are measured from.
struct OrbitalFrame {
  OrbitState reference;         // centre-of-mass reference orbit state at the analysis time
  double gravitational_parameter = 0.0;  // G (M_s + M_p) of the reference orbit
  double reference_energy = 0.0;         // E_0 (J/kg)
  PlanetPotential planet;                // escape criterion with a planet (effect `planet`)
};

struct Fragment {
  RigidBodyProperties body;        // mass, count, axes, spin, I_D, lambda, ...
  double orbital_energy = 0.0;     // E' = |V|^2/2 - mu/|R| (J/kg)
  double energy_change_fraction = 0.0;  // f_E = (E' - E_0)/|E_0|; NaN for parabolic E_0 = 0
  bool escaping = false;           // E' > G M_J/a_J (0 without a planet)
  double v_infinity = 0.0;         // sqrt(2 (E' - G M_J/a_J)) when escaping, else 0
  double periastron_distance = 0.0;  // of the osculating heliocentric orbit (m)
  double eccentricity = 0.0;
  double exposure_time = 0.0;      // s since periastron (see flyby_stage)
};

// Osculating orbit of a state about a point mass mu.
struct OsculatingOrbit {
  double energy = 0.0, periastron_distance = 0.0, eccentricity = 0.0;
};
OsculatingOrbit osculating_orbit(const Eigen::Vector3d& r, const Eigen::Vector3d& v, double mu);

struct FragmentCatalogue {
  std::vector<std::int64_t> particle_fragment;  // per particle, index into `fragments`
  std::vector<Fragment> fragments;              // sorted by mass, largest first
};

// Groups (and optionally merges) the particles, analyses every fragment and sorts
// them by mass (ties by lowest particle index, so the order is reproducible).
FragmentCatalogue find_fragments(const ParticleArrays& p, const FragmentOptions& options,
                                 const OrbitalFrame& frame, double star_gm);

// Rigid-body and orbital analysis of given labels (0 .. n-1), unsorted.
std::vector<Fragment> analyse_fragments(const ParticleArrays& p,
                                        const std::vector<std::int64_t>& labels,
                                        std::size_t n_groups, const OrbitalFrame& frame);

// Particles on the surface of their group (labels 0 .. n-1), for the exposure time
// that the thermal stage starts from. Approximate, for star-shaped groups: directions
// from the group's centre are binned on a cube map with k x k cells per face,
// k ~ 0.63 count^(1/3) (about half the ~4.8 count^(2/3) surface spheres of a ball per
// bin); a sphere is on the surface when its outer edge |d| + r reaches within one
// diameter of the farthest edge in its bin. Groups of fewer than 30 are all surface.
std::vector<char> surface_particles(const ParticleArrays& p, const std::vector<std::int64_t>& labels,
                                    std::size_t n_groups);

// Whether the table carries `fragments/exposure_time`: dem.h5's does; a table found in a
// single state (`tidalfrag fragments`) has no exposure history to take it from.
enum class ExposureColumn { written, left_out };

// Writes `fragments/...` as documented in docs/artifacts.md (dem.h5, `tidalfrag fragments`).
void write_fragment_table(ArtifactWriter& out, const std::vector<Fragment>& fragments,
                          ExposureColumn exposure = ExposureColumn::written);

}  // namespace tidalfrag::dem
