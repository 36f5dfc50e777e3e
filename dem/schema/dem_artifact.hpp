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

// ---- dem.h5 diagnostics/ (and the checkpoint's run/series/): one column per sample ----
// Names inside the group (dem/flyby/flyby_record.cpp pairs each with its value).
inline const DatasetSpec diagnostics_time{"time", "s", "time since periastron"};
inline const DatasetSpec diagnostics_distance{"distance", "m", "star to centre-of-mass distance on the Kepler orbit"};
inline const DatasetSpec diagnostics_kinetic_energy{"kinetic_energy", "J",
                                                    "translational kinetic energy in the orbiting frame"};
inline const DatasetSpec diagnostics_rotational_energy{"rotational_energy", "J",
                                                       "kinetic energy of the spheres' spins"};
inline const DatasetSpec diagnostics_gravitational_energy{"gravitational_energy", "J",
                                                          "mutual gravitational energy of the spheres"};
inline const DatasetSpec diagnostics_spring_energy{
    "spring_energy", "J", "energy stored in the normal, tangential, rolling and twisting springs"};
inline const DatasetSpec diagnostics_cohesion_energy{"cohesion_energy", "J",
                                                     "cohesive bond energy, -c_p (2 beta R_r)^2 x per contact"};
inline const DatasetSpec diagnostics_external_energy{"external_energy", "J",
                                                     "potential energy in the tidal (and planet) field"};
inline const DatasetSpec diagnostics_total_energy{"total_energy", "J", "sum of the six energies above"};
inline const DatasetSpec diagnostics_momentum_x{"momentum_x", "kg m/s", "total linear momentum, x"};
inline const DatasetSpec diagnostics_momentum_y{"momentum_y", "kg m/s", "total linear momentum, y"};
inline const DatasetSpec diagnostics_momentum_z{"momentum_z", "kg m/s", "total linear momentum, z"};
inline const DatasetSpec diagnostics_angular_momentum_x{"angular_momentum_x", "kg m^2/s",
                                                        "orbital plus spin angular momentum about the origin, x"};
inline const DatasetSpec diagnostics_angular_momentum_y{"angular_momentum_y", "kg m^2/s",
                                                        "orbital plus spin angular momentum about the origin, y"};
inline const DatasetSpec diagnostics_angular_momentum_z{"angular_momentum_z", "kg m^2/s",
                                                        "orbital plus spin angular momentum about the origin, z"};
inline const DatasetSpec diagnostics_max_overlap_fraction{"max_overlap_fraction", "1",
                                                          "largest overlap over the smaller radius of its pair"};
inline const DatasetSpec diagnostics_contact_count{"contact_count", "1", "sphere pairs in contact"};
inline const DatasetSpec diagnostics_touching_groups{
    "touching_groups", "1", "groups of touching spheres (friends-of-friends at the link fraction)"};
// The group in dem.h5.
inline constexpr const char* kDiagnosticsGroup = "diagnostics";

// ---- Root attributes -------------------------------------------------------------------
namespace attr {
// The star, the orbit and the fragment rule: dem.h5 and `tidalfrag fragments` files.
inline const AttributeSpec star_mass{"star_mass", "kg", "mass of the star"};
inline const AttributeSpec periastron_distance{"periastron_distance", "m",
                                               "periastron of the parent's reference orbit"};
inline const AttributeSpec eccentricity{"eccentricity", "1", "eccentricity of the parent's reference orbit"};
inline const AttributeSpec link_fraction{"link_fraction", "1",
                                         "friends-of-friends gap over the smaller radius that links two spheres"};
inline const AttributeSpec fragment_min_spheres{
    kFragmentMinSpheresAttribute, "1",
    "rows with fewer spheres are groups, not fragments, for every reader (core/fragment_rule.hpp); "
    "absent in older files, read as 2"};
// Why and when the run stopped (dem.h5).
inline const AttributeSpec start_time{"start_time", "s", "time since periastron the flyby started at"};
inline const AttributeSpec end_time{"end_time", "s", "time since periastron the flyby ended at"};
inline const AttributeSpec stop_reason{
    "stop_reason", "",
    "end_time: the fixed end; converged: the fragment table was unchanged over the window (end_time: converged); "
    "cap: convergence.max_time reached first"};
inline const AttributeSpec convergence_last_change{
    "convergence_last_change", "s", "end_time: converged only: time since periastron of the table's last change"};
inline const AttributeSpec convergence_window{"convergence_window", "s",
                                              "end_time: converged only: how long the table had to stay unchanged"};
inline const AttributeSpec convergence_max_time{"convergence_max_time", "s",
                                                "end_time: converged only: the latest end (the cap)"};
inline const AttributeSpec convergence_checks{"convergence_checks", "1",
                                              "end_time: converged only: comparisons of the table made"};
inline const AttributeSpec convergence_minimum_mass{
    "convergence_minimum_mass", "kg", "end_time: converged only: the smallest fragment mass the comparison counts"};
inline const AttributeSpec convergence_mass_tolerance{
    "convergence_mass_tolerance", "1", "end_time: converged only: relative change of the largest mass allowed"};
inline const AttributeSpec convergence_count_tolerance{
    "convergence_count_tolerance", "1", "end_time: converged only: change of the fragment count allowed"};
// The body and the frame f_E is measured in (dem.h5; body_mass and reference_energy also
// in `tidalfrag fragments` files).
inline const AttributeSpec reference_energy{"reference_energy", "J/kg",
                                            "the parent's heliocentric orbital energy E_0 that f_E is measured from"};
inline const AttributeSpec reference_gravitational_parameter{"reference_gravitational_parameter", "m^3/s^2",
                                                             "G M_star of the reference orbit"};
inline const AttributeSpec body_mass{"body_mass", "kg", "mass of the parent body"};
inline const AttributeSpec body_radius{"body_radius", "m", "radius of the parent body (the aggregate's)"};
inline const AttributeSpec bulk_density{"bulk_density", "kg/m^3", "bulk density of the parent body (the aggregate's)"};
// The contact law and the step the flyby ran with.
inline const AttributeSpec time_step{"time_step", "s", "the integration step"};
inline const AttributeSpec steps{"steps", "1", "steps taken"};
inline const AttributeSpec k_N{"k_N", "N/m", "normal stiffness of the contact law"};
inline const AttributeSpec impact_speed{
    "impact_speed", "m/s",
    "the speed k_N was derived for (expected_max_speed, else the escape speed); 0 when k_N is given"};
// The settled start (flyby relax, docs/scene_flyby.md): dem.h5 and the checkpoint's run/.
inline const AttributeSpec start_coordination{"start_coordination", "1", "2 contacts / N at the start of the flyby"};
inline const AttributeSpec start_previous_coordination{"start_previous_coordination", "1",
                                                       "the same one relax window earlier"};
inline const AttributeSpec start_stored_coordination{"start_stored_coordination", "1",
                                                     "2 contacts / N of the pile as the aggregate stored it"};
inline const AttributeSpec start_max_overlap{"start_max_overlap", "1",
                                             "largest overlap over the smaller radius at the start"};
inline const AttributeSpec start_mean_overlap{"start_mean_overlap", "1",
                                              "mean overlap over the smaller radius at the start"};
inline const AttributeSpec start_kinetic_to_potential{
    "start_kinetic_to_potential", "1", "(K + K_rot)/|U| at the end of the relax, before velocities are zeroed"};
inline const AttributeSpec start_contact_histories{"start_contact_histories", "1",
                                                   "contacts carrying a non-zero tangential spring into the flyby"};
inline const AttributeSpec relax_duration{"relax_duration", "s",
                                          "time the pile was relaxed at the flyby's contact stiffness"};
inline const AttributeSpec relax_contact_times{"relax_contact_times", "1", "relax duration over the contact time"};
inline const AttributeSpec relax_steps{"relax_steps", "1", "steps of the relax"};
inline const AttributeSpec relax_radius_change{"relax_radius_change", "1",
                                               "relative change of the second-moment radius during the relax"};
inline const AttributeSpec relax_stop_reason{
    "relax_stop_reason", "",
    "levelled: coordination and (K + K_rot)/|U| levelled off; cap: the relax time limit came first"};
// Sintering (flyby.effects: sintering).
inline const AttributeSpec sintering_time{"sintering_time", "s", "time since periastron of sintering; NaN without"};
inline const AttributeSpec sintering_cohesion{"sintering_cohesion", "Pa", "cohesion after sintering; 0 without"};
// How the run went, not what it computed (no cache key holds these).
inline const AttributeSpec resumed{"resumed", "1", "1: the run continued from a checkpoint"};
inline const AttributeSpec wall_time{
    "wall_time", "s", "the whole run: every segment before a resume, up to its checkpoint, plus the last one"};
inline const AttributeSpec segment_wall_time{"segment_wall_time", "s", "the last segment alone"};
inline const AttributeSpec segments{"segments", "1", "1 plus the number of resumes"};
inline const AttributeSpec thread_counts{
    "thread_counts", "",
    "the thread counts the last segment ran on, in order (e.g. 2,1,2: the flyby follows the machine's load); "
    "every count gives the same bits"};
inline const AttributeSpec thread_changes{"thread_changes", "1", "changes among thread_counts"};
// Files holding one flyby state: snapshots and `tidalfrag fragments` tables.
inline const AttributeSpec state_time{"time", "s", "time since periastron of the state the file holds"};
inline const AttributeSpec source{"source", "", "the state file the table was found in"};
inline const AttributeSpec source_schema{"source_schema", "", "that file's schema"};
// The checkpoint's engine state (dem/engine/checkpoint.cpp), besides state_time, steps,
// time_step and k_N above.
inline const AttributeSpec clock_origin{
    "clock_origin", "s", "time = clock_origin + (steps - step_origin) time_step, before and after a resume"};
inline const AttributeSpec step_origin{"step_origin", "1", "the step count at clock_origin"};
inline const AttributeSpec k_S{"k_S", "N/m", "tangential stiffness of the contact law"};
inline const AttributeSpec effective_modulus{"effective_modulus", "Pa",
                                             "E* of the Hertz normal law; only when that law runs"};
inline const AttributeSpec cohesion{"cohesion", "Pa", "cohesion of the contact law"};
inline const AttributeSpec fast_forces_valid{"fast_forces_valid", "1",
                                             "1: forces/ hold the last step's forces, so the next step reuses them"};
// The checkpoint's run/ group (dem/flyby/flyby_checkpoint.cpp), besides the settled start.
inline const AttributeSpec scene_key{"scene_key", "",
                                     "hash of the resolved flyby section, orbit, star and aggregate: a checkpoint "
                                     "with another is never resumed"};
inline const AttributeSpec build{"build", "", "the version+commit that wrote the checkpoint"};
inline const AttributeSpec next_exposure{"next_exposure", "s", "time since periastron of the next exposure sample"};
inline const AttributeSpec next_diagnostic{"next_diagnostic", "s",
                                           "time since periastron of the next diagnostics sample"};
inline const AttributeSpec checkpoint_wall_time{"wall_time", "s", "wall time of the segments so far"};
inline const AttributeSpec checkpoint_segments{"segments", "1", "segments so far, this one included"};
}  // namespace attr

// ---- Every dataset and root attribute, in write order (docs/artifacts.md) ----------------
// The fragment table as dem.h5 holds it, but for parent_surface (written after it);
// `tidalfrag fragments` leaves out exposure_time.
inline const std::vector<DatasetSpec>& fragment_table_datasets() {
  static const std::vector<DatasetSpec> list = {mass,
                                                count,
                                                a,
                                                b,
                                                c,
                                                b_over_a,
                                                c_over_a,
                                                bulk_density,
                                                spin,
                                                effective_spin_period,
                                                dynamic_inertia,
                                                rotation_index,
                                                orbital_energy,
                                                energy_change_fraction,
                                                escaping,
                                                v_infinity,
                                                periastron_distance,
                                                eccentricity,
                                                exposure_time,
                                                centre_of_mass,
                                                velocity,
                                                principal_moments,
                                                principal_axes,
                                                angular_momentum};
  return list;
}
// A flyby state's particles (dem.h5, snapshots, `tidalfrag fragments` files).
inline const std::vector<DatasetSpec>& state_datasets() {
  static const std::vector<DatasetSpec> list = {state_position, state_velocity, state_spin, particle_radius,
                                                particle_mass};
  return list;
}
inline const std::vector<DatasetSpec>& datasets() {
  static const std::vector<DatasetSpec> list = [] {
    std::vector<DatasetSpec> l = state_datasets();
    l.push_back(particle_fragment);
    l.push_back(particle_exposure_time);
    l.insert(l.end(), fragment_table_datasets().begin(), fragment_table_datasets().end());
    l.push_back(parent_surface);
    l.push_back(initial_spin);
    l.push_back(builds);
    return l;
  }();
  return list;
}
// The series under diagnostics/, in the order dem.h5 lists them.
inline const std::vector<DatasetSpec>& diagnostics_datasets() {
  static const std::vector<DatasetSpec> list = {diagnostics_time,
                                                diagnostics_distance,
                                                diagnostics_kinetic_energy,
                                                diagnostics_rotational_energy,
                                                diagnostics_gravitational_energy,
                                                diagnostics_spring_energy,
                                                diagnostics_cohesion_energy,
                                                diagnostics_external_energy,
                                                diagnostics_total_energy,
                                                diagnostics_momentum_x,
                                                diagnostics_momentum_y,
                                                diagnostics_momentum_z,
                                                diagnostics_angular_momentum_x,
                                                diagnostics_angular_momentum_y,
                                                diagnostics_angular_momentum_z,
                                                diagnostics_max_overlap_fraction,
                                                diagnostics_contact_count,
                                                diagnostics_touching_groups};
  return list;
}
// The settled start's attributes, in write order (dem.h5 and the checkpoint's run/).
inline const std::vector<AttributeSpec>& start_attributes() {
  static const std::vector<AttributeSpec> list = {attr::start_coordination,        attr::start_previous_coordination,
                                                  attr::start_stored_coordination, attr::start_max_overlap,
                                                  attr::start_mean_overlap,        attr::start_kinetic_to_potential,
                                                  attr::start_contact_histories,   attr::relax_duration,
                                                  attr::relax_contact_times,       attr::relax_steps,
                                                  attr::relax_radius_change};
  return list;
}
inline const std::vector<AttributeSpec>& orbit_and_rule_attributes() {
  static const std::vector<AttributeSpec> list = {attr::star_mass, attr::periastron_distance, attr::eccentricity,
                                                  attr::link_fraction, attr::fragment_min_spheres};
  return list;
}
inline const std::vector<AttributeSpec>& attributes() {
  static const std::vector<AttributeSpec> list = [] {
    std::vector<AttributeSpec> l = orbit_and_rule_attributes();
    for (const AttributeSpec& spec :
         {attr::end_time, attr::stop_reason, attr::convergence_last_change, attr::convergence_window,
          attr::convergence_max_time, attr::convergence_checks, attr::convergence_minimum_mass,
          attr::convergence_mass_tolerance, attr::convergence_count_tolerance, attr::start_time, attr::reference_energy,
          attr::reference_gravitational_parameter, attr::body_mass, attr::body_radius, attr::bulk_density,
          attr::time_step, attr::steps, attr::k_N, attr::impact_speed})
      l.push_back(spec);
    l.insert(l.end(), start_attributes().begin(), start_attributes().end());
    for (const AttributeSpec& spec :
         {attr::relax_stop_reason, attr::sintering_time, attr::sintering_cohesion, attr::resumed, attr::wall_time,
          attr::segment_wall_time, attr::segments, attr::thread_counts, attr::thread_changes})
      l.push_back(spec);
    return l;
  }();
  return list;
}
// A snapshot: the state, its touching groups, and its time.
inline const std::vector<DatasetSpec>& snapshot_datasets() {
  static const std::vector<DatasetSpec> list = [] {
    std::vector<DatasetSpec> l = state_datasets();
    l.push_back(snapshot_group);
    return l;
  }();
  return list;
}
inline const std::vector<AttributeSpec>& snapshot_attributes() {
  static const std::vector<AttributeSpec> list = {attr::state_time};
  return list;
}
// A `tidalfrag fragments` file.
inline const std::vector<DatasetSpec>& fragments_file_datasets() {
  static const std::vector<DatasetSpec> list = [] {
    std::vector<DatasetSpec> l = state_datasets();
    l.push_back(particle_fragment);
    for (const DatasetSpec& d : fragment_table_datasets())
      if (std::string(d.name) != exposure_time.name) l.push_back(d);  // a state has no exposure history
    return l;
  }();
  return list;
}
inline const std::vector<AttributeSpec>& fragments_file_attributes() {
  static const std::vector<AttributeSpec> list = [] {
    std::vector<AttributeSpec> l = {attr::source, attr::source_schema, attr::state_time};
    l.insert(l.end(), orbit_and_rule_attributes().begin(), orbit_and_rule_attributes().end());
    l.push_back(attr::body_mass);
    l.push_back(attr::reference_energy);
    return l;
  }();
  return list;
}

// The checkpoint's root attributes and its run/ group's, in write order.
inline const std::vector<AttributeSpec>& checkpoint_attributes() {
  static const std::vector<AttributeSpec> list = {
      attr::state_time, attr::steps, attr::clock_origin,      attr::step_origin, attr::time_step,
      attr::k_N,        attr::k_S,   attr::effective_modulus, attr::cohesion,    attr::fast_forces_valid};
  return list;
}
inline const std::vector<AttributeSpec>& checkpoint_run_attributes() {
  static const std::vector<AttributeSpec> list = [] {
    std::vector<AttributeSpec> l = {
        attr::scene_key,          attr::build, attr::next_exposure, attr::next_diagnostic, attr::checkpoint_wall_time,
        attr::checkpoint_segments};
    l.insert(l.end(), start_attributes().begin(), start_attributes().end());
    l.push_back(attr::relax_stop_reason);
    return l;
  }();
  return list;
}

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
