#pragma once
// The contract of dem.h5 (schema tidalfrag.dem), written by the flyby stage
// (dem/flyby/flyby_stage.cpp, the table by dem/flyby/fragments.cpp) and read by the thermal, drift,
// outgassing and light-curve stages and the pipeline; also of the files the flyby
// writes beside it: its snapshots, its checkpoint and `tidalfrag fragments` tables
// (docs/artifacts.md). Header-only, core only (core/schema.hpp): a reader includes
// this contract, never the flyby's code.
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/fragment_rule.hpp"
#include "core/schema.hpp"

namespace tidalfrag::dem_artifact {

// ---- The particle state (dem.h5, snapshots, checkpoints, fragment tables) ----------
inline const DatasetSpec particle_position{"particles/position", "m", "sphere centres (N x 3)", ValueRule::finite};
inline const DatasetSpec particle_radius{"particles/radius", "m", "sphere radius", ValueRule::positive};
inline const DatasetSpec particle_mass{"particles/mass", "kg", "sphere mass", ValueRule::positive};
inline const DatasetSpec particle_fragment{"particles/fragment", "1",
                                           "fragment id (row of fragments/), 0 = the largest"};
inline const DatasetSpec snapshot_group{"particles/fragment", "1", "touching group (friends-of-friends, no merging)"};
inline const DatasetSpec particle_exposure_time{"particles/exposure_time", "s",
                                                "time since periastron at which the particle was first on a surface"};
// dem.h5's final state and the snapshots (dem/aggregate/aggregate_io.cpp, write_particles):
// positions and velocities in the frame of the reference orbit; radius and mass as above.
inline const DatasetSpec state_position{"particles/position", "m",
                                        "position relative to the reference centre of mass (N x 3)",
                                        ValueRule::finite};
inline const DatasetSpec state_velocity{"particles/velocity", "m/s", "velocity relative to the reference orbit (N x 3)",
                                        ValueRule::finite};
inline const DatasetSpec state_spin{"particles/spin", "rad/s", "angular velocity (N x 3)", ValueRule::finite};

// ---- dem.h5's record of the run (dem/flyby/flyby_stage.cpp) ---------------------------
inline const DatasetSpec initial_spin{
    "initial_spin", "rad/s",
    "angular velocity of the rigid rotation the pile started with (flyby.initial_spin)", ValueRule::finite};
inline const DatasetSpec builds{"builds", "1",
                                "the builds (version+commit) that ran the flyby, in order; more than one only after "
                                "tidalfrag run --resume-across-builds"};

// ---- The fragment table, one row per touching (or merged bound) group, by mass -----
inline const DatasetSpec mass{"fragments/mass", "kg", "fragment mass, rows sorted by mass (largest first)",
                              ValueRule::positive};
inline const DatasetSpec count{"fragments/count", "1", "number of particles"};
inline const DatasetSpec a{"fragments/a", "m", "equivalent-ellipsoid long semi-axis, a = sqrt(5 (B + C - A)/(2 M))",
                           ValueRule::positive};
inline const DatasetSpec b{"fragments/b", "m", "intermediate semi-axis", ValueRule::positive};
inline const DatasetSpec c{"fragments/c", "m", "short semi-axis", ValueRule::positive};
inline const DatasetSpec b_over_a{"fragments/b_over_a", "1", "b/a"};
inline const DatasetSpec c_over_a{"fragments/c_over_a", "1", "c/a"};
inline const DatasetSpec bulk_density{"fragments/bulk_density", "kg/m^3", "M / (4/3 pi a b c)", ValueRule::positive};
inline const DatasetSpec spin{"fragments/spin", "rad/s",
                              "spin_vector: angular velocity I^-1 L about the centre of mass (n x 3)"};
inline const DatasetSpec effective_spin_period{"fragments/effective_spin_period", "s",
                                               "2 pi / omega_e, omega_e = 2 T_rot/|L| (Scheeres et al. 2000); "
                                               "+inf for a body that does not turn",
                                               ValueRule::positive_or_infinite};
inline const DatasetSpec dynamic_inertia{"fragments/dynamic_inertia", "kg m^2", "I_D = |L|^2 / (2 T_rot)"};
inline const DatasetSpec rotation_index{"fragments/rotation_index", "1",
                                        "lambda: 1 short-axis, 0 intermediate, -1 long-axis principal rotation"};
inline const DatasetSpec orbital_energy{
    "fragments/orbital_energy", "J/kg",
    "heliocentric specific orbital energy E' (reference orbit + centre-of-mass offset)"};
inline const DatasetSpec energy_change_fraction{
    "fragments/energy_change_fraction", "1", "f_E = (E' - E_0)/|E_0|; NaN for a parabolic reference orbit (E_0 = 0)"};
inline const DatasetSpec escaping{"fragments/escaping", "1", "1 if E' exceeds the escape energy (0, or G M_J/a_J)"};
inline const DatasetSpec v_infinity{"fragments/v_infinity", "m/s", "speed at infinity, 0 when bound",
                                    ValueRule::nonnegative};
inline const DatasetSpec periastron_distance{
    "fragments/periastron_distance", "m",
    "periastron of the fragment's osculating heliocentric orbit at the end time"};
inline const DatasetSpec eccentricity{"fragments/eccentricity", "1",
                                      "eccentricity of the osculating heliocentric orbit"};
inline const DatasetSpec exposure_time{
    "fragments/exposure_time", "s",
    "time since periastron at which the fragment's surface was first exposed "
    "(median over its surface particles; the flyby start for the parent surface)"};
inline const DatasetSpec parent_surface{
    "fragments/parent_surface", "1",
    "1: the fragment's surface was already on the parent's surface at the flyby start "
    "(exposed since before the encounter; thermal exposure 'fragment' starts it at "
    "formation.start_time), 0: freshly exposed at exposure_time"};
inline const DatasetSpec centre_of_mass{"fragments/centre_of_mass", "m",
                                        "centre of mass relative to the reference centre of mass (n x 3)"};
inline const DatasetSpec velocity{"fragments/velocity", "m/s",
                                  "centre-of-mass velocity relative to the reference orbit (n x 3)"};
inline const DatasetSpec principal_moments{"fragments/principal_moments", "kg m^2",
                                           "principal moments A <= B <= C (n x 3)", ValueRule::nonnegative};
inline const DatasetSpec principal_axes{
    "fragments/principal_axes", "1",
    "rotation matrix R (body -> dem frame), row-major R00 R01 R02 R10 ... per row; "
    "column j is the principal axis of principal_moments[j] (n x 9)",
    ValueRule::finite};
inline const DatasetSpec angular_momentum{
    "fragments/angular_momentum", "kg m^2/s",
    "angular momentum about the centre of mass, particle spins included (n x 3)"};

// ---- The checkpoint, flyby_checkpoint/simulation.h5 (dem/engine/checkpoint.cpp) -------
// The engine's state in the caller's order: particle_position, particle_radius and
// particle_mass above, and these.
inline const DatasetSpec checkpoint_velocity{"particles/velocity", "m/s", "sphere velocities (N x 3)",
                                             ValueRule::finite};
inline const DatasetSpec checkpoint_spin{"particles/spin", "rad/s", "sphere angular velocities (N x 3)",
                                         ValueRule::finite};
inline const DatasetSpec particle_inertia{"particles/inertia", "kg m^2", "sphere moment of inertia",
                                          ValueRule::positive};
inline const DatasetSpec contact_first{"contacts/first", "1",
                                       "first sphere of each contact with a history (caller index)"};
inline const DatasetSpec contact_second{"contacts/second", "1",
                                        "second sphere of each contact with a history (caller index)"};
inline const DatasetSpec fast_acceleration{"forces/fast_acceleration", "m/s^2",
                                           "contact and field acceleration of the last step (N x 3)"};
inline const DatasetSpec angular_acceleration{"forces/angular_acceleration", "rad/s^2",
                                              "angular acceleration of the last step (N x 3)"};
// The flyby's record so far, in group run/ (dem/flyby/flyby_checkpoint.cpp); the
// diagnostics series under run/series/ are named in dem/flyby/flyby_record.cpp.
inline const DatasetSpec checkpoint_builds{"run/builds", "1", "the builds that ran the segments so far, in order"};
inline const DatasetSpec checkpoint_exposure{"run/exposure", "s",
                                             "first time each particle was on a surface (NaN: not yet)"};
// The path inside the group it is written to (run/ in the checkpoint).
inline const DatasetSpec convergence_state{"convergence_state", "1",
                                           "ConvergenceTracker state (resumes end_time: converged)"};

// ---- Schemas -------------------------------------------------------------------------
// dem.h5: what the next stages read.
inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.dem",
                                1,
                                {mass, a, b, c, bulk_density, escaping, v_infinity, effective_spin_period,
                                 periastron_distance, eccentricity, exposure_time},
                                {mass, a, b, c, bulk_density, v_infinity, effective_spin_period, principal_moments,
                                 principal_axes},
                                {}};
  return s;
}
// `tidalfrag fragments SCENE STATE`: dem.h5's table for any flyby state.
inline const ArtifactSchema& fragments_schema() {
  static const ArtifactSchema s{"tidalfrag.dem_fragments", 1, {mass, count, a, b, c, particle_fragment}, {}, {}};
  return s;
}
// dem_snapshots/snapshot_NNNN.h5.
inline const ArtifactSchema& snapshot_schema() {
  static const ArtifactSchema s{
      "tidalfrag.dem_snapshot", 1, {particle_position, particle_radius, particle_mass, snapshot_group}, {}, {}};
  return s;
}
// flyby_checkpoint/simulation.h5: the engine's state, and in group run/ the flyby's
// record so far (dem/flyby/flyby_checkpoint.hpp).
inline const ArtifactSchema& checkpoint_schema() {
  static const ArtifactSchema s{"tidalfrag.dem_checkpoint", 1, {particle_position, particle_radius, particle_mass},
                                {}, {}};
  return s;
}

// ---- The typed reader ------------------------------------------------------------------
// The columns other stages read, one entry per row. Optional columns are empty when the
// file predates them.
struct FragmentTable {
  std::vector<double> mass, a, b, c, bulk_density, v_infinity, effective_spin_period;
  std::vector<double> periastron_distance, eccentricity, exposure_time;
  std::vector<std::int64_t> count, escaping;
  std::vector<std::int64_t> parent_surface;  // optional
  std::int64_t min_spheres = kDefaultFragmentMinSpheres;
  std::size_t rows() const { return mass.size(); }
};

// The rule recorded in a dem.h5 (the default when it predates the attribute).
inline std::int64_t fragment_min_spheres(const ArtifactReader& dem) {
  if (!dem.has_attribute("/", kFragmentMinSpheresAttribute)) return kDefaultFragmentMinSpheres;
  const double v = dem.attribute_double("/", kFragmentMinSpheresAttribute);
  if (!(v >= 1.0) || v != std::floor(v))
    throw ArtifactError(dem.path().string() + ": attribute " + kFragmentMinSpheresAttribute +
                        " must be a whole number >= 1");
  return static_cast<std::int64_t>(v);
}

namespace detail {
template <class T>
void read_column(const ArtifactReader& r, const DatasetSpec& d, std::vector<T>& out, std::size_t rows,
                 bool optional) {
  if (optional && !r.has(d.name)) return;
  if constexpr (std::is_same_v<T, double>)
    out = r.read_doubles(d.name);
  else
    out = r.read_ints(d.name);
  if (out.size() != rows)
    throw ArtifactError(r.path().string() + ": " + d.name + " has " + std::to_string(out.size()) +
                        " rows, fragments/mass " + std::to_string(rows) + " (the file is damaged)");
}
}  // namespace detail

// Which columns a reader needs; every reader needs mass, count and escaping (the
// fragment rule and the selection).
enum Columns : unsigned {
  shape_columns = 1u << 0,    // a, b, c
  density_column = 1u << 1,   // bulk_density
  motion_columns = 1u << 2,   // v_infinity, effective_spin_period
  orbit_columns = 1u << 3,    // periastron_distance, eccentricity, exposure_time, parent_surface
  all_columns = ~0u
};

inline FragmentTable read_fragment_table(const ArtifactReader& r, unsigned columns = all_columns) {
  FragmentTable t;
  t.mass = r.read_doubles(mass.name);
  const std::size_t n = t.mass.size();
  detail::read_column(r, count, t.count, n, false);
  detail::read_column(r, escaping, t.escaping, n, false);
  if (columns & shape_columns) {
    detail::read_column(r, a, t.a, n, false);
    detail::read_column(r, b, t.b, n, false);
    detail::read_column(r, c, t.c, n, false);
  }
  if (columns & density_column) detail::read_column(r, bulk_density, t.bulk_density, n, false);
  if (columns & motion_columns) {
    detail::read_column(r, v_infinity, t.v_infinity, n, false);
    detail::read_column(r, effective_spin_period, t.effective_spin_period, n, false);
  }
  if (columns & orbit_columns) {
    detail::read_column(r, periastron_distance, t.periastron_distance, n, false);
    detail::read_column(r, eccentricity, t.eccentricity, n, false);
    detail::read_column(r, exposure_time, t.exposure_time, n, false);
    detail::read_column(r, parent_surface, t.parent_surface, n, true);
  }
  t.min_spheres = fragment_min_spheres(r);
  return t;
}

// Per row: 1 if the row is a fragment under the recorded rule.
inline std::vector<char> fragment_rows(const FragmentTable& t) {
  std::vector<char> keep(t.rows());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = is_fragment(t.count[i], t.min_spheres) ? 1 : 0;
  return keep;
}

// The rows a stage's `fragments:` selection keeps (core/fragment_rule.hpp).
inline std::vector<std::size_t> select_rows(const FragmentTable& t, const FragmentSelection& selection,
                                            const std::function<bool(std::size_t)>& also = {}) {
  return select_fragment_rows(t.count, t.mass, t.escaping, t.min_spheres, selection, also);
}

}  // namespace tidalfrag::dem_artifact

namespace tidalfrag {
// The selection on a dem.h5 file, for callers that need no other column.
inline std::vector<std::size_t> select_fragment_rows(const ArtifactReader& dem, const FragmentSelection& selection,
                                                     const std::function<bool(std::size_t)>& also = {}) {
  return dem_artifact::select_rows(dem_artifact::read_fragment_table(dem, 0u), selection, also);
}
}  // namespace tidalfrag
