#pragma once
// The soft-sphere DEM engine (docs/model.md sections 4-6): contacts with four components,
// self-gravity (gravity/), external fields (e.g. the stellar tide), kick-drift-kick
// leapfrog with multi-rate gravity, OpenMP with results independent of the thread
// schedule (pair forces go to per-pair buffers, gathered per particle in a fixed order).
//
// Internally the particles sit in slots sorted along a space-filling curve, re-sorted
// at neighbour rebuilds (dem/engine/spatial_order.hpp); every result is the same bit for bit
// as with the caller's order, and everything the engine shows is in the caller's order.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/engine/effects.hpp"
#include "dem/engine/material.hpp"
#include "dem/engine/particles.hpp"

namespace tidalfrag {
class ArtifactWriter;
}

namespace tidalfrag::dem {

class GravitySolver;
class ContactEngine;
struct ContactState;

// An external acceleration field, e.g. the stellar tide; plugged in as an effect.
class ExternalField {
 public:
  virtual ~ExternalField() = default;
  // Adds accelerations at simulation time t (s, the clock of Simulation::time()).
  // `p` and the outputs are in the engine's slot order: ids[k] is the caller's index
  // of the particle in slot k (a field that treats particles alike can ignore it).
  virtual void add_accelerations(double t, const ParticleArrays& p, const std::uint32_t* ids,
                                 double* ax, double* ay, double* az) const = 0;
  // Potential energy (J) of the particles in the field, for the energy diagnostic.
  virtual double potential_energy(double /*t*/, const ParticleArrays& /*p*/) const { return 0.0; }
  // The engine's thread count changed (Simulation::set_threads, between steps): a field
  // that runs its own loop on the engine's threads takes the new count. It must change
  // no result (const: the count is how the field runs, not what it computes).
  virtual void set_threads(int /*threads*/) const {}
};

struct SimulationOptions {
  double time_step = 0.0;       // s; 0 = contact_time / steps_per_contact
  double steps_per_contact = 30.0;
  // Gravity refreshed every gravity_interval contact steps (impulse splitting,
  // r-RESPA: half kick of k dt, k contact steps, half kick of k dt).
  int gravity_interval = 1;
  std::string gravity = "tree";  // tree | direct | none (none also when self_gravity is off)
  double opening_angle = 0.5;
  int tree_leaf_size = 8;
  bool quadrupole = true;
  // Only the engine's effects (engine_effects(), dem/engine/effects.hpp); the normal
  // spring-dashpot is always on. Any other effect is an error.
  DemEffects effects = {DemEffect::self_gravity, DemEffect::friction, DemEffect::rolling, DemEffect::twisting};
  int threads = 0;                 // 0 = OpenMP default
  double start_time = 0.0;         // s, the clock's value at construction
  // Verlet skin as a fraction of the smallest radius; the neighbour list is rebuilt
  // when any particle moved more than half the skin since the last build.
  double skin_fraction = 0.5;
  double overlap_warning = 0.03;   // of the pair's smaller radius: warn (once per run)
  double overlap_abort = 0.25;     // of the pair's smaller radius: throw SimulationError
  // Keep the particles sorted along a Morton curve (re-sorted at neighbour rebuilds).
  // Changes speed only, never a result; off is for the tests that show that.
  bool spatial_order = true;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A setting that cannot work with the material (a time step above the stability limit),
// naming its key in the integration section ("time_step", "steps_per_contact"): a stage
// reports it at that key of its scene (exit 2).
class SettingError : public std::invalid_argument {
 public:
  SettingError(std::string key, const std::string& message)
      : std::invalid_argument(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// The contact time step (docs/model.md section 5): `time_step` when > 0, else
// contact_time / steps_per_contact. A given step above half the contact time t_c of the
// lightest pair is refused (SettingError at "time_step"): leapfrog on a spring is stable
// for dt < 2/omega = (2/pi) t_c, and below two steps per contact time the contacts are
// not resolved at all.
double resolve_time_step(double time_step, double steps_per_contact, const ResolvedMaterial& material);

struct PhaseTimings {  // wall seconds accumulated since construction
  double neighbours = 0.0;
  double contacts = 0.0;
  double gravity = 0.0;
  double external = 0.0;
  double integration = 0.0;
  double total() const { return neighbours + contacts + gravity + external + integration; }
};

struct Diagnostics {
  double time = 0.0;
  std::uint64_t steps = 0;
  double kinetic_energy = 0.0;        // translational, J
  double rotational_energy = 0.0;     // J
  double gravitational_energy = 0.0;  // J (0 when gravity is off)
  double spring_energy = 0.0;         // normal + tangential + rolling + twisting springs, J
  double cohesion_energy = 0.0;       // -c_p (2 beta R_r)^2 x per contact, J
  double external_energy = 0.0;       // J
  double total_energy() const {
    return kinetic_energy + rotational_energy + gravitational_energy + spring_energy +
           cohesion_energy + external_energy;
  }
  double linear_momentum[3] = {0, 0, 0};   // kg m/s
  double angular_momentum[3] = {0, 0, 0};  // orbital + spin about the origin, kg m^2/s
  double max_overlap_fraction = 0.0;   // overlap / smaller radius of the pair
  double mean_overlap_fraction = 0.0;  // over contacts
  std::uint32_t max_overlap_i = 0, max_overlap_j = 0;
  std::size_t contact_count = 0;
  std::size_t neighbour_pairs = 0;
  std::uint64_t neighbour_rebuilds = 0;
  std::uint64_t gravity_evaluations = 0;
  PhaseTimings timings;
};

class Simulation {
 public:
  // Validates the particles and options (throws std::invalid_argument with what is
  // wrong), resolves the material (k_N, k_S, time step) and builds the neighbour list.
  Simulation(ParticleArrays particles, MaterialParameters material, SimulationOptions options);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  void add_external_field(std::shared_ptr<const ExternalField> field);
  // Multiplies every velocity and spin by `factor` (a settling drag applied between
  // steps); positions and cached forces are kept.
  void damp_velocities(double factor);
  // Sintering: switches cohesion on (or changes c_p) mid-run.
  void set_cohesion(double c_p);
  // The thread count from the next step on (>= 1; the flyby follows the machine's load
  // with it): the contacts, the neighbour list, gravity and the external fields take it,
  // with their per-thread scratch resized. Changes no bit of any result, whenever it is
  // called: every sum runs in a fixed order whatever the count.
  void set_threads(int threads);
  int threads() const { return threads_; }

  // One kick-drift-kick step of time_step(). Throws SimulationError on a NaN or an
  // overlap above options.overlap_abort (with the time and the particle ids).
  void step();
  // Steps until time() >= t (at most one step past). `progress` is called every
  // `progress_every` steps.
  void advance_to(double t, const std::function<void(const Simulation&)>& progress = {},
                  std::uint64_t progress_every = 1000);

  double time() const { return time_; }
  double time_step() const { return dt_; }
  std::uint64_t step_count() const { return steps_; }
  // The particles in the caller's order (a copy kept until the next step when the
  // slots are not in that order).
  const ParticleArrays& particles() const;
  // Edits the particles (caller's order, e.g. a frame change or a spin-up); the count
  // must stay. Invalidates cached forces and forces a neighbour rebuild, keeping the
  // contact history of surviving pairs.
  void edit_particles(const std::function<void(ParticleArrays&)>& edit);
  // The pairs that hold a spring history (caller ids, first < second, sorted) with
  // their histories (dem/engine/contact_engine.hpp), and the history of such a state carried
  // onto the pairs of this simulation's current list (pairs it does not have start
  // from rest): how a settled pile hands its contacts to the next run, as a checkpoint
  // restart does.
  ContactState contact_state() const;
  void restore_contact_state(const ContactState& state);
  // ids[slot]: the caller's index of the particle in each internal slot (for tests and
  // benchmarks that check the space-filling-curve order).
  const std::vector<std::uint32_t>& slot_ids() const { return ids_; }
  const ResolvedMaterial& material() const { return material_; }
  const SimulationOptions& options() const { return options_; }
  bool has_effect(DemEffect effect) const;

  // Pairs (i < j) whose spheres overlap now, sorted.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts() const;
  // Energies (the gravitational one costs one potential evaluation, which rebuilds the
  // gravity solver's tree: not const), momenta, overlaps.
  Diagnostics diagnostics();
  // Cheap subset: overlaps, contacts, counters, timings (no energies, no gravity call).
  Diagnostics quick_diagnostics() const;

  // Full state (particles, clock, step count, contact history, resolved material) as
  // HDF5 (schema tidalfrag.dem_checkpoint); best written at a multiple of
  // gravity_interval steps so the restart is exact. `also`, when given, writes the
  // caller's own state into the same file before it is committed (the flyby's run
  // record, dem/flyby/flyby_checkpoint.hpp): one file, so the two can never disagree.
  void write_checkpoint(const std::filesystem::path& path,
                        const std::function<void(ArtifactWriter&)>& also = {}) const;
  static Simulation read_checkpoint(const std::filesystem::path& path, MaterialParameters material,
                                    SimulationOptions options);
  // The same, with the external fields the checkpointed run had: they are attached
  // before the cached fast forces (which include them) are restored, so those forces
  // stay valid and the first step after the resume is exact. (add_external_field on a
  // restored simulation invalidates them.)
  static Simulation read_checkpoint(const std::filesystem::path& path, MaterialParameters material,
                                    SimulationOptions options,
                                    std::vector<std::shared_ptr<const ExternalField>> fields);

 private:
  void compute_fast_forces(double history_dt);  // contacts + external at time_
  void compute_gravity();
  void kick(double dt_half);
  void kick_gravity(double dt_half);
  void check_state() const;
  void rebuild_neighbours();
  void sort_slots();
  std::uint32_t id_of(std::uint32_t slot) const { return slot < ids_.size() ? ids_[slot] : slot; }

  ParticleArrays particles_;             // in slot order
  std::vector<std::uint32_t> ids_;       // ids_[slot] = the caller's index
  bool slots_in_caller_order_ = true;
  mutable ParticleArrays caller_view_;   // particles_ in the caller's order
  mutable bool caller_view_valid_ = false;
  ResolvedMaterial material_;
  SimulationOptions options_;
  double dt_ = 0.0;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  double clock_origin_ = 0.0;          // time_ = clock_origin_ + (steps_ - step_origin_) dt_
  std::uint64_t step_origin_ = 0;
  int threads_ = 1;
  std::unique_ptr<ContactEngine> contacts_;
  std::unique_ptr<GravitySolver> gravity_;
  std::vector<std::shared_ptr<const ExternalField>> fields_;
  // Accelerations: fast (contacts + external), slow (gravity); torques / inertia.
  std::vector<double> fax_, fay_, faz_, alx_, aly_, alz_, gax_, gay_, gaz_;
  bool fast_valid_ = false;
  bool gravity_valid_ = false;
  bool overlap_warned_ = false;
  bool rebuild_pending_ = false;
  std::uint64_t gravity_evaluations_ = 0;
  PhaseTimings timings_;
};

// Settling under a drag of time scale tau (the aggregate builder and the relax): after
// every step each velocity and spin is multiplied by exp(-dt / tau), while
// `keep_going(sim)` holds (asked before the first step and after each).
template <typename KeepGoing>
void step_under_drag(Simulation& sim, double tau, KeepGoing keep_going) {
  const double factor = std::exp(-sim.time_step() / tau);
  while (keep_going(static_cast<const Simulation&>(sim))) {
    sim.step();
    sim.damp_velocities(factor);
  }
}

}  // namespace tidalfrag::dem
