#include "dem/flyby/flyby_stage.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/hash.hpp"
#include "core/interrupt.hpp"
#include "core/log.hpp"
#include "core/number_format.hpp"
#include "core/safe_file.hpp"
#include "core/version.hpp"
#include "dem/aggregate/aggregate_io.hpp"
#include "dem/flyby/flyby_checkpoint.hpp"
#include "dem/flyby/flyby_config.hpp"
#include "dem/flyby/flyby_convergence.hpp"
#include "dem/flyby/flyby_record.hpp"
#include "dem/flyby/flyby_snapshots.hpp"
#include "dem/flyby/fragments.hpp"
#include "dem/flyby/initial_spin.hpp"
#include "dem/engine/material.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/engine/simulation.hpp"
#include "dem/flyby/tidal_field.hpp"
#include "dem/engine/work_estimate.hpp"
#include "dem/schema/dem_artifact.hpp"
#include "dem/artifact_summaries.hpp"

namespace tidalfrag::dem {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
namespace attr = dem_artifact::attr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// A fragment whose (median) surface particle was already on a surface at the first
// exposure sample, taken at the flyby's start, shows the parent's original surface:
// that surface has been illuminated since long before the encounter, so the flyby
// start is only a lower bound on its exposure, not its exposure time.
std::vector<std::int64_t> parent_surface_flags(const std::vector<Fragment>& fragments, double start) {
  std::vector<std::int64_t> flags(fragments.size(), 0);
  for (std::size_t k = 0; k < fragments.size(); ++k)
    flags[k] = fragments[k].exposure_time <= start ? 1 : 0;
  return flags;
}

// The run's headline: fragments under the shared rule (core/fragment_rule.hpp); single
// spheres below it are counted apart.
void log_fragment_summary(const std::vector<Fragment>& fragments, const FlybyConfig& cfg,
                          double body_mass, std::uint64_t steps, double wall_total, std::int64_t segments) {
  std::size_t counted = 0, big = 0, escaping = 0, below = 0;
  for (const auto& f : fragments) {
    if (!is_fragment(static_cast<std::int64_t>(f.body.count), cfg.fragment_min_spheres)) {
      ++below;
      continue;
    }
    ++counted;
    if (f.body.mass >= cfg.statistics_min_mass) ++big;
    if (f.escaping) ++escaping;
  }
  log::info("flyby: " + std::to_string(counted) + (counted == 1 ? " fragment" : " fragments") + " of >= " +
            std::to_string(cfg.fragment_min_spheres) + " spheres (" + std::to_string(big) + " >= " +
            readable_number(cfg.statistics_min_mass, 3) + " kg, " + std::to_string(escaping) + " escaping) and " +
            std::to_string(below) + " smaller groups; largest " +
            readable_number(fragments.front().body.mass / body_mass, 4) + " of the mass; " + std::to_string(steps) +
            " steps in " + format_duration(wall_total) +
            (segments > 1 ? " over " + std::to_string(segments) + " segments (resumed)" : std::string()));
}

// Start where the tide reaches start_tidal_fraction of the surface gravity, or the
// scene's start_time.
double flyby_start_time(const FlybyConfig& cfg, const KeplerOrbit& orbit, double star_mass, double body_mass,
                        double body_radius, bool warn) {
  if (cfg.start_time) return *cfg.start_time;
  double d = tidal_onset_distance(star_mass, body_mass, body_radius, cfg.start_tidal_fraction);
  if (d <= orbit.periastron_distance()) {
    if (warn)
      log::warn("flyby: the tide never reaches " + readable_number(cfg.start_tidal_fraction, 3) +
                " of the surface gravity on this orbit; starting at periastron");
    d = orbit.periastron_distance();
  }
  if (orbit.eccentricity() < 1.0) d = std::min(d, orbit.semi_major_axis() * (1.0 + orbit.eccentricity()));
  return -orbit.time_at_distance(d);
}

// --- the stage -----------------------------------------------------------------------

// The stage in one constant (core/stage.hpp): what the pipeline plans, caches, verifies
// and summarises it by.
const StageDescriptor& flyby_descriptor() {
  static const StageDescriptor descriptor = [] {
    StageDescriptor s;
    s.name = "flyby";
    s.description = "DEM tidal flyby of the rubble pile past the star, sintering, fragment statistics";
    s.artifact = "dem";
    s.inputs = {"aggregate"};
    s.sections = {"flyby"};
    s.effects = DemEffects::all().names();
    // How often progress is printed and when checkpoints are written: a resume is
    // bit-exact (docs/artifacts.md "Faults"), so neither changes a number in dem.h5.
    s.result_neutral_keys = {"flyby.progress_interval", "flyby.checkpoint"};
    s.output = {&dem_artifact::schema(), &dem_summary, &dem_headlines};
    s.plot = {"plot_dem.py", {"{artifact}", "-o", "{plots}"}};
    s.side_outputs = {{&dem_artifact::snapshot_schema(), &snapshot_summary},
                      {&dem_artifact::fragments_schema(), &fragments_summary},
                      {&dem_artifact::checkpoint_schema(), nullptr}};
    s.commands = {{"fragments",
                   "The fragment table of a flyby snapshot, checkpoint or dem.h5, under a scene's flyby settings",
                   "dem_snapshots/snapshot_NNNN.h5, flyby_checkpoint/simulation.h5 or dem.h5",
                   "Output file (default: <state name>_fragments.h5 beside the state; for a checkpoint, in its "
                   "output folder)",
                   "Print the fragment table, one row a fragment"}};
    return s;
  }();
  return descriptor;
}

// Where `tidalfrag fragments` writes without -o: <state name>_fragments.h5 beside the
// state, or beside the output folder's artifacts for a checkpoint (its folder is the
// flyby's own, removed when the run ends).
fs::path default_fragments_file(const fs::path& state) {
  fs::path dir = state.parent_path();
  if (dir.filename() == "flyby_checkpoint") dir = dir.parent_path();
  return dir / (state.stem().string() + "_fragments.h5");
}

class FlybyStage final : public Stage {
 public:
  const StageDescriptor& descriptor() const override { return flyby_descriptor(); }

  void configure(ConfigNode& root, const SceneHeader& scene) override {
    config_ = read_flyby_config(root.child("flyby"), scene);
    config_->run_identity = root.resolved_sections_yaml({"flyby"}, result_neutral_keys());
  }

  // Memory and work before the run: the pile's size, and its steps from the contact time
  // the material gives this pile (the same resolution the run makes), at the engine's
  // measured cost per particle-step for these options (dem/engine/work_estimate.hpp): a guard
  // against runs of years, not an ETA.
  ResourceEstimate estimate(const StageContext& context) const override {
    ResourceEstimate e;
    const auto input = context.inputs.find("aggregate");
    if (!config_ || input == context.inputs.end()) return e;
    const FlybyConfig& cfg = *config_;
    const StoredAggregate agg = read_aggregate(input->second);
    const double n = static_cast<double>(agg.particles.size());
    const double body_mass = agg.particles.total_mass();
    const KeplerOrbit orbit = make_reference_orbit(cfg.star.mass, body_mass, cfg.orbit.periastron_distance,
                                                   cfg.orbit.eccentricity);
    const double start = flyby_start_time(cfg, orbit, cfg.star.mass, body_mass, agg.body_radius, false);
    const ResolvedMaterial m = resolve_material(cfg.material, agg.particles);
    // A stiffness or contact time that overflowed would give a NaN step, 0 steps and a
    // NaN artifact: refused at the key that set it, before anything runs.
    if (const auto fault = material_fault(m)) context.scene_error("flyby.material." + fault->key, fault->message);
    // The engine's own step (and its limit, leapfrog on the stiffest pair), resolved here
    // so that `validate` finds a refused step on an existing pile, not only the run
    // after the aggregate.
    double dt = 0.0;
    try {
      dt = resolve_time_step(cfg.integration.time_step, cfg.integration.steps_per_contact, m);
    } catch (const SettingError& e) {
      context.scene_error("flyby.integration." + e.key(), std::string(e.what()) + " (" + input->second.string() + ")");
    }
    double steps = std::max(0.0, cfg.end_time - start) / dt;
    if (cfg.relax) steps += cfg.relax_criterion.max_contact_times * m.contact_time / dt;
    e.memory_bytes = 1200.0 * n + 64.0 * 1048576.0;
    e.key = "the pile's size (inputs.aggregate or aggregate.count)";
    e.detail = readable_number(n, 3) + " spheres x ~1.2 KB";
    const StepCost cost = engine_step_cost(cfg.integration, agg.particles.size());
    e.cpu_seconds = steps * n * cost.total();
    e.work_keys = "flyby.material.max_overlap_fraction (or k_N), flyby.integration.time_step, "
                  "flyby.integration.gravity_interval, flyby.end_time";
    // With end_time: converged the end is the cap: the run usually stops well before it.
    e.work_detail = readable_number(n, 3) + " spheres x " + (cfg.end_converged ? "at most " : "") + readable_number(steps, 3) + " steps of " +
                    readable_number(dt, 3) + " s" +
                    (cfg.end_converged
                         ? " to the convergence cap at +" + readable_number(cfg.end_time / constants::hour, 3) + " h"
                         : std::string()) +
                    " (contact time " +
                    readable_number(m.contact_time, 3) + " s, k_N " + readable_number(m.k_N, 3) + " N/m); " + cost.detail;
    return e;
  }

  void run(const StageContext& context, ArtifactWriter& out) override;

  // `tidalfrag fragments SCENE STATE` (descriptor().commands).
  std::string run_command(const std::string& name, const StageCommandRequest& request) const override {
    if (name != "fragments") return Stage::run_command(name, request);
    if (!config_) throw std::logic_error("tidalfrag fragments: the flyby stage is not configured");
    const fs::path target = request.output.empty() ? default_fragments_file(request.input) : request.output;
    const std::size_t rows = write_fragments_of_state(*config_, request.input, target);
    std::string text = target.string() + ": " + std::to_string(rows) + " rows\n" +
                       fragments_summary(ArtifactReader(target));
    if (request.print) text += fragment_table_text(ArtifactReader(target));
    return text;
  }

 private:
  std::optional<FlybyConfig> config_;
};

// The key a checkpoint must carry to be resumed by this run: the resolved flyby
// section less its result-neutral keys, the star, the orbit and the aggregate, and this
// build (another build's state only with --resume-across-builds). The key of the whole
// section (checkpoint settings included), which earlier versions wrote, is accepted too.
CheckpointKey checkpoint_key(const FlybyConfig& cfg, const StoredAggregate& agg, double body_mass) {
  const auto run_key = [&](const std::string& section) {
    std::ostringstream key_text;
    key_text.precision(17);
    key_text << section << "|star " << cfg.star.mass << "|orbit " << cfg.orbit.periastron_distance << " "
             << cfg.orbit.eccentricity << "|aggregate " << agg.hash << " " << agg.particles.size() << " "
             << body_mass;
    return content_hash(key_text.str());
  };
  return {run_key(cfg.run_identity.empty() ? cfg.resolved : cfg.run_identity),
          std::string(kSoftwareVersion) + "+" + kGitCommit, run_key(cfg.resolved)};
}

// The simulation at the flyby's start, with the external fields attached: resumed from
// this run's checkpoint, or built from the aggregate (settled at the flyby's k_N with
// `relax`, dem/flyby/relax.hpp; then spun up with `initial_spin`).
struct FlybyStart {
  std::optional<Simulation> sim;
  RunRecord rec;
  bool resumed = false;
};

// This run's checkpoint resumed, when `checkpoint` is one and agrees with its state.
std::optional<FlybyStart> resumed_from(const fs::path& checkpoint, const CheckpointKey& key, bool across_builds,
                                       const FlybyConfig& cfg, std::size_t n, const SimulationOptions& options,
                                       const std::vector<std::shared_ptr<const ExternalField>>& fields) {
  std::uint64_t saved_steps = 0;
  auto saved = read_checkpoint_record(checkpoint, key, across_builds, &saved_steps);
  if (!saved) return std::nullopt;
  Simulation restored = Simulation::read_checkpoint(checkpoint, cfg.material, options, fields);
  if (restored.step_count() != saved_steps || saved->exposure.size() != n) {
    log::warn("flyby: checkpoint and its state disagree; starting afresh");
    return std::nullopt;
  }
  FlybyStart s;
  s.sim.emplace(std::move(restored));
  s.rec = std::move(*saved);
  s.resumed = true;
  log::info("flyby: resuming from " + checkpoint.string() + " at t = " + readable_number(s.sim->time() / constants::hour, 4) +
            " h (step " + std::to_string(s.sim->step_count()) + ")");
  return s;
}

FlybyStart start_or_resume(const FlybyConfig& cfg, StoredAggregate& agg, const SimulationOptions& options,
                           const std::vector<std::shared_ptr<const ExternalField>>& fields,
                           const fs::path& checkpoint, const CheckpointKey& key, bool across_builds,
                           double start) {
  const std::size_t n = agg.particles.size();
  if (cfg.resume) {
    if (auto s = resumed_from(checkpoint, key, across_builds, cfg, n, options, fields)) return std::move(*s);
    // Not this run's: kept, and this run's own may be among those kept earlier.
    if (cfg.checkpoints) keep_checkpoint_aside(checkpoint);
    if (restore_checkpoint(checkpoint, key, across_builds))
      if (auto s = resumed_from(checkpoint, key, across_builds, cfg, n, options, fields)) return std::move(*s);
  }
  // Starting afresh overwrites flyby_checkpoint/simulation.h5 at the first checkpoint:
  // whatever is there now is kept (with checkpoints off, nothing is written there).
  if (cfg.checkpoints) keep_checkpoint_aside(checkpoint);
  FlybyStart s;
  if (cfg.relax) {
    // The aggregate was settled with a softer spring; no tide yet. The flyby starts
    // from the settled pile with its contact histories.
    const SettledStart settled = settle_for_flyby(std::move(agg.particles), cfg.material, options, cfg.relax_criterion);
    const StartReport& r = settled.report;
    s.rec.start = start_values(r);
    s.rec.relax_stop_reason = r.stop_reason;
    log::info("flyby: settled the pile at k_N = " + readable_number(settled.k_N, 3) + " N/m for " + readable_number(r.duration, 3) + " s (" +
              readable_number(r.contact_times, 4) + " contact times, " + std::to_string(r.steps) + " steps, " + r.stop_reason +
              "): coordination " + readable_number(r.stored_coordination, 3) + " -> " + readable_number(r.coordination, 3) + ", max overlap " +
              readable_number(100 * r.max_overlap, 3) + "%, K/|U| " + readable_number(r.kinetic_to_potential, 3) + ", radius change " +
              readable_number(r.radius_change, 3) + ", " + std::to_string(r.histories) + " contact histories kept");
    s.sim.emplace(simulation_from_start(settled, cfg.material, options, fields));
  } else {
    s.sim.emplace(agg.particles, cfg.material, options);
    for (const auto& f : fields) s.sim->add_external_field(f);
  }
  if (cfg.initial_spin) {
    // After the settle, so the pile starts rigidly rotating with its contacts intact.
    s.sim->edit_particles([&](ParticleArrays& p) { set_rigid_rotation(p, *cfg.initial_spin); });
    const auto& w = *cfg.initial_spin;
    log::info("flyby: initial rigid spin (" + readable_number(w[0], 3) + ", " + readable_number(w[1], 3) + ", " + readable_number(w[2], 3) + ") rad/s, period " +
              readable_number(2 * constants::pi / std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) / constants::hour, 4) +
              " h");
  }
  s.rec.exposure.assign(n, kNaN);
  s.rec.next_exposure = start;
  s.rec.next_diagnostic = start;
  return s;
}

// Each fragment's exposure time: the median over its surface particles of the first
// exposure sample that found each on a surface.
void assign_exposure_times(FragmentCatalogue& cat, const ParticleArrays& p, const std::vector<double>& exposure) {
  const std::vector<char> surface = surface_particles(p, cat.particle_fragment, cat.fragments.size());
  std::vector<std::vector<double>> times(cat.fragments.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (surface[i]) times[static_cast<std::size_t>(cat.particle_fragment[i])].push_back(exposure[i]);
  for (std::size_t k = 0; k < cat.fragments.size(); ++k) cat.fragments[k].exposure_time = median(times[k]);
}

// The reference orbit's frame at time t, for the fragments' heliocentric analysis.
OrbitalFrame orbital_frame_at(const KeplerOrbit& orbit, const PlanetPotential& planet, double t) {
  OrbitalFrame f;
  f.reference = orbit.state_at(t);
  f.gravitational_parameter = orbit.gravitational_parameter();
  f.reference_energy = orbit.specific_energy();
  f.planet = planet;
  return f;
}

// The root attributes dem.h5 and a `tidalfrag fragments` file share: the star, the
// orbit and the fragment rule the table was found under.
void write_orbit_and_rule_attributes(ArtifactWriter& out, const FlybyConfig& cfg) {
  write_attribute(out, attr::star_mass, cfg.star.mass);
  write_attribute(out, attr::periastron_distance, cfg.orbit.periastron_distance);
  write_attribute(out, attr::eccentricity, cfg.orbit.eccentricity);
  write_attribute(out, attr::link_fraction, cfg.fragments.link_fraction);
  write_attribute(out, attr::fragment_min_spheres, cfg.fragment_min_spheres);
}

// How the run went, for dem.h5's root attributes.
struct FlybyOutcome {
  double start = 0.0;         // s since periastron
  double end = 0.0;           // s since periastron, as reached
  std::string stop_reason;    // end_time, converged or cap
  const ConvergenceTracker* convergence = nullptr;  // with end_time: converged
  bool resumed = false;
  double wall_time = 0.0;          // s, the whole run: every segment, resumed ones included
  double segment_wall_time = 0.0;  // s, the segment that finished it
  std::int64_t segments = 1;       // 1 + the number of resumes
  std::vector<std::string> builds;  // the builds that ran it, in order (one unless resumed across builds)
  std::vector<int> thread_counts;   // the counts the last segment ran on, in order (following the load)
};

// dem.h5 (docs/artifacts.md).
void write_dem_artifact(ArtifactWriter& out, const FlybyConfig& cfg, const Simulation& sim,
                        const FragmentCatalogue& cat, const RunRecord& rec, const OrbitalFrame& frame,
                        const StoredAggregate& agg, double body_mass, const FlybyOutcome& o) {
  write_particles(out, sim.particles());
  write(out, dem_artifact::particle_fragment, cat.particle_fragment);
  write(out, dem_artifact::particle_exposure_time, rec.exposure);
  write_fragment_table(out, cat.fragments);
  write(out, dem_artifact::parent_surface, parent_surface_flags(cat.fragments, o.start));
  write_series(out, "diagnostics", rec.series);
  write_orbit_and_rule_attributes(out, cfg);
  write_attribute(out, attr::end_time, o.end);
  write_attribute(out, attr::stop_reason, o.stop_reason);
  if (o.convergence) {
    write_attribute(out, attr::convergence_last_change, o.convergence->last_change());
    write_attribute(out, attr::convergence_window, cfg.convergence.window);
    write_attribute(out, attr::convergence_max_time, cfg.convergence.max_time);
    write_attribute(out, attr::convergence_checks, static_cast<std::int64_t>(o.convergence->checks()));
    write_attribute(out, attr::convergence_minimum_mass, cfg.convergence.minimum_mass);
    write_attribute(out, attr::convergence_mass_tolerance, cfg.convergence.mass_tolerance);
    write_attribute(out, attr::convergence_count_tolerance, cfg.convergence.count_tolerance);
  }
  write_attribute(out, attr::start_time, o.start);
  write_attribute(out, attr::reference_energy, frame.reference_energy);
  write_attribute(out, attr::reference_gravitational_parameter, frame.gravitational_parameter);
  write_attribute(out, attr::body_mass, body_mass);
  write_attribute(out, attr::body_radius, agg.body_radius);
  write_attribute(out, attr::bulk_density, agg.bulk_density);
  write_attribute(out, attr::time_step, sim.time_step());
  write_attribute(out, attr::steps, static_cast<std::int64_t>(sim.step_count()));
  write_attribute(out, attr::k_N, sim.material().k_N);
  write_attribute(out, attr::impact_speed, sim.material().impact_speed);
  write_start_record(out, rec);
  if (cfg.initial_spin)
    write(out, dem_artifact::initial_spin, std::vector<double>(cfg.initial_spin->begin(), cfg.initial_spin->end()));
  write_attribute(out, attr::sintering_time, cfg.sintering ? cfg.sintering_time : kNaN);
  write_attribute(out, attr::sintering_cohesion, cfg.sintering ? cfg.sintering_cohesion : 0.0);
  write_attribute(out, attr::resumed, static_cast<std::int64_t>(o.resumed ? 1 : 0));
  write_attribute(out, attr::wall_time, o.wall_time);
  write_attribute(out, attr::segment_wall_time, o.segment_wall_time);
  write_attribute(out, attr::segments, o.segments);
  // How the last segment ran, not what it computed (every count gives the same bits).
  std::string counts;
  for (const int t : o.thread_counts) counts += (counts.empty() ? "" : ",") + std::to_string(t);
  write_attribute(out, attr::thread_counts, counts);
  write_attribute(out, attr::thread_changes, static_cast<std::int64_t>(o.thread_counts.size()) - 1);
  write(out, dem_artifact::builds, o.builds);
}

// --- the stepping loop and its events -----------------------------------------------

// The run's events between steps, each at its own time: sintering (cohesion switched on
// at flyby.sintering.time), surface-exposure samples, diagnostics and snapshots. Run
// after every step, so a checkpoint written afterwards captures them and a resume
// continues with the same sequence.
class FlybyEvents {
 public:
  FlybyEvents(const FlybyConfig& cfg, const KeplerOrbit& orbit, Simulation& sim, RunRecord& rec,
              SnapshotSeries& snapshots, double start)
      : cfg_(cfg),
        orbit_(orbit),
        sim_(sim),
        rec_(rec),
        snapshots_(snapshots),
        diagnostic_interval_(cfg.diagnostic_interval > 0.0 ? cfg.diagnostic_interval
                                                           : (cfg.end_time - start) / 200.0),
        sintered_(cfg.sintering && sim.time() >= cfg.sintering_time) {}

  // A fresh start takes the events due at the start time (a resumed run took them
  // before its checkpoint, and its cohesion came back with it).
  void begin(bool resumed) {
    if (resumed) return;
    if (cfg_.sintering && sim_.time() >= cfg_.sintering_time) sinter_now();
    process();
  }

  void process() {
    const double t = sim_.time();
    if (cfg_.sintering && !sintered_ && t >= cfg_.sintering_time) sinter_now();
    if (t >= rec_.next_exposure) {
      sample_exposure(sim_.particles(), touching_groups(sim_.particles(), cfg_.fragments.link_fraction), t,
                      rec_.exposure);
      while (rec_.next_exposure <= t) rec_.next_exposure += cfg_.exposure_interval;
    }
    if (t >= rec_.next_diagnostic) {
      record_diagnostics(sim_, orbit_, cfg_.fragments.link_fraction, rec_);
      while (rec_.next_diagnostic <= t) rec_.next_diagnostic += diagnostic_interval_;
    }
    // Simulation::particles() copies the slots into caller order; per step that was 6% of
    // an N = 20,000 flyby, so it is fetched only when a snapshot is due.
    if (snapshots_.due(t)) snapshots_.take_due(t, sim_.particles(), cfg_.fragments.link_fraction);
  }

 private:
  void sinter_now() {
    sim_.set_cohesion(cfg_.sintering_cohesion);
    sintered_ = true;
    log::info("flyby: sintering at t = " + readable_number(sim_.time() / constants::hour, 4) + " h: cohesion c_p = " +
              readable_number(cfg_.sintering_cohesion, 3) + " Pa");
  }

  const FlybyConfig& cfg_;
  const KeplerOrbit& orbit_;
  Simulation& sim_;
  RunRecord& rec_;
  SnapshotSeries& snapshots_;
  double diagnostic_interval_;
  bool sintered_;
};

// end_time: converged (dem/flyby/flyby_convergence.hpp): the fragment table is compared every
// check_interval; the run stops once it has not changed for the window.
class ConvergenceCheck {
 public:
  ConvergenceCheck(const FlybyConfig& cfg, const KeplerOrbit& orbit, RunRecord& rec, double now)
      : cfg_(cfg), orbit_(orbit), rec_(rec), tracker_(cfg.convergence) {
    if (!cfg.end_converged) return;
    if (!rec.convergence.empty())
      tracker_.restore(rec.convergence);
    else
      tracker_.set_next_check(std::max(now, cfg.convergence.after));
  }
  const ConvergenceTracker& tracker() const { return tracker_; }

  // True once the table has stopped changing; checks only when one is due.
  bool converged(const Simulation& sim) {
    const double t = sim.time();
    if (!cfg_.end_converged || t < tracker_.next_check()) return false;
    const FragmentCatalogue now = find_fragments(sim.particles(), cfg_.fragments,
                                                 orbital_frame_at(orbit_, cfg_.planet, t),
                                                 constants::G * cfg_.star.mass);
    const bool done =
        tracker_.check(t, fragment_signature(now, cfg_.fragment_min_spheres, cfg_.convergence.minimum_mass));
    double next = tracker_.next_check();
    while (next <= t) next += cfg_.convergence.check_interval;
    tracker_.set_next_check(next);
    rec_.convergence = tracker_.state();
    return done;
  }

 private:
  const FlybyConfig& cfg_;
  const KeplerOrbit& orbit_;
  RunRecord& rec_;
  ConvergenceTracker tracker_;
};

// When the loop writes a checkpoint: every checkpoint.interval simulated seconds, every
// checkpoint.wall_interval wall seconds, and on SIGINT or SIGTERM.
class CheckpointSchedule {
 public:
  CheckpointSchedule(const FlybyConfig& cfg, double now)
      : cfg_(cfg),
        last_wall_(Clock::now()),
        next_time_(cfg.checkpoint_interval > 0.0 ? now + cfg.checkpoint_interval : kInf) {}
  bool due(double t) const {
    const double wall_since = std::chrono::duration<double>(Clock::now() - last_wall_).count();
    return cfg_.checkpoints && (t >= next_time_ || wall_since >= cfg_.checkpoint_wall_interval);
  }
  void written(double t) {
    last_wall_ = Clock::now();
    while (next_time_ <= t) next_time_ += cfg_.checkpoint_interval;
  }

 private:
  const FlybyConfig& cfg_;
  Clock::time_point last_wall_;
  double next_time_;
};

struct LoopResult {
  std::string stop_reason;  // end_time, converged or cap
  double wall_time = 0.0;   // s
  bool wrote_checkpoint = false;
  std::vector<int> thread_counts;  // the counts it ran on, in order
};

// Steps from the current time to the end (end_time, or convergence, or its cap), with
// the events after every step, and the convergence checks and checkpoints at
// gravity-interval boundaries, where a restart is exact; a progress line as it goes.
// Every 64 steps it asks `follow_threads` (when given) for the thread count to run on
// (the machine's load changed): any count gives the same bits.
LoopResult step_to_end(Simulation& sim, const FlybyConfig& cfg, const KeplerOrbit& orbit, double start,
                       FlybyEvents& events, ConvergenceCheck& convergence, const RunRecord& rec,
                       const CheckpointKey& run_key, const fs::path& checkpoint,
                       const std::function<int(int)>& follow_threads) {
  LoopResult result;
  result.thread_counts = {sim.threads()};
  result.stop_reason = cfg.end_converged ? "cap" : "end_time";
  const double end = cfg.end_time;
  const InterruptDeferral signals;
  CheckpointSchedule schedule(cfg, sim.time());
  // With end_time: converged, 100% is the cap and the table's line says how close the
  // run is to converging.
  ProgressReporter progress("flyby", cfg.progress_interval, cfg.end_converged ? "cap in" : "ETA");
  const auto wall_start = Clock::now();
  auto last_detail_wall = wall_start - std::chrono::hours(1);
  const std::uint64_t first_step = sim.step_count();
  const auto interval = static_cast<std::uint64_t>(std::max(1, cfg.integration.gravity_interval));
  std::string detail;
  const auto progress_detail = [&](double t) {
    const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
    const double rate = wall > 0 ? static_cast<double>(sim.step_count() - first_step) / wall : 0.0;
    return "t=" + readable_number(t / constants::hour, 4) + " h  r=" + readable_number(orbit.distance_at(t), 3) + " m  contacts=" +
           std::to_string(sim.quick_diagnostics().contact_count) + "  " + readable_number(rate, 3) + " steps/s" +
           (cfg.end_converged ? "  " + convergence_progress(convergence.tracker(), t) : std::string());
  };

  while (sim.time() + 0.5 * sim.time_step() < end) {
    sim.step();
    events.process();
    const double t = sim.time();
    if (sim.step_count() % interval == 0 && convergence.converged(sim)) {
      result.stop_reason = "converged";
      log::info("flyby: the fragment table has not changed since t = " +
                readable_number(convergence.tracker().last_change() / constants::hour, 4) + " h; stopping at t = " +
                readable_number(t / constants::hour, 4) + " h");
      break;
    }
    if (sim.step_count() % interval == 0) {
      if (signals.pending() != 0 || schedule.due(t)) {
        write_checkpoint(sim, rec, run_key, checkpoint,
                         std::chrono::duration<double>(Clock::now() - wall_start).count());
        result.wrote_checkpoint = true;
        schedule.written(t);
      }
      if (signals.pending() != 0)
        throw std::runtime_error("flyby: interrupted by signal " + std::to_string(signals.pending()) +
                                 " at t = " + readable_number(t / constants::hour, 5) + " h; checkpoint written to " +
                                 checkpoint.string() + "; run the scene again to resume");
    }
    if ((sim.step_count() & 63u) == 0) {
      if (follow_threads) {
        const int threads = std::max(1, follow_threads(sim.threads()));
        if (threads != sim.threads()) {
          sim.set_threads(threads);
          result.thread_counts.push_back(threads);
        }
      }
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_detail_wall).count() >= 1.0) {
        detail = progress_detail(t);
        last_detail_wall = now;
      }
      progress.update((t - start) / (end - start), detail);
    }
  }
  result.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
  progress.finish(progress_detail(sim.time()));  // at the final time, not the last update's
  return result;
}

void FlybyStage::run(const StageContext& context, ArtifactWriter& out) {
  if (!config_) throw std::logic_error("flyby: run() called before configure()");
  const FlybyConfig& cfg = *config_;
  const auto input = context.inputs.find("aggregate");
  if (input == context.inputs.end())
    throw std::runtime_error("flyby: needs the 'aggregate' artifact (aggregate.h5) as input");
  StoredAggregate agg = read_aggregate(input->second);
  const std::size_t n = agg.particles.size();
  const double body_mass = agg.particles.total_mass();
  const double star_mass = cfg.star.mass;
  const KeplerOrbit orbit = make_reference_orbit(star_mass, body_mass, cfg.orbit.periastron_distance,
                                                 cfg.orbit.eccentricity);

  const double start = flyby_start_time(cfg, orbit, star_mass, body_mass, agg.body_radius, true);
  if (!(start < cfg.end_time))
    context.scene_error("flyby.end_time", "the flyby starts at " + readable_number(start, 3) + " s, not before end_time " +
                                              readable_number(cfg.end_time, 3) + " s (times are seconds since periastron)");
  if (!cfg.snapshot_times.empty() && cfg.snapshot_times.front() < start)
    throw ConfigError(context.scene ? context.scene->file : std::string("scene"), 0, 0, "flyby.snapshots.times",
                      "snapshot time " + readable_number(cfg.snapshot_times.front(), 3) + " s is before the flyby starts (t = " +
                          readable_number(start, 3) + " s, where the tide reaches start_tidal_fraction); allowed: times within "
                          "the run, or set flyby.start_time");
  SimulationOptions options = cfg.integration;
  options.threads = context.threads;
  options.start_time = start;

  const CheckpointKey run_key = checkpoint_key(cfg, agg, body_mass);
  const fs::path checkpoint = checkpoint_file(context.output_dir);
  std::vector<std::shared_ptr<const ExternalField>> fields;
  if (cfg.effects.has(DemEffect::stellar_tide))
    fields.push_back(std::make_shared<StellarTide>(star_mass, orbit, options.threads));
  FlybyStart begun =
      start_or_resume(cfg, agg, options, fields, checkpoint, run_key, context.resume_across_builds, start);
  Simulation& sim = *begun.sim;
  RunRecord& rec = begun.rec;
  const bool resumed = begun.resumed;

  SnapshotSeries snapshots(context.output_dir, cfg.snapshot_times, n, sim.time(), resumed);
  FlybyEvents events(cfg, orbit, sim, rec, snapshots, start);
  events.begin(resumed);
  ConvergenceCheck convergence(cfg, orbit, rec, sim.time());
  FlybyOutcome outcome;
  outcome.start = start;
  outcome.convergence = cfg.end_converged ? &convergence.tracker() : nullptr;
  outcome.resumed = resumed;
  const LoopResult loop = step_to_end(sim, cfg, orbit, start, events, convergence, rec, run_key, checkpoint,
                                     context.follow_threads);
  outcome.stop_reason = loop.stop_reason;
  outcome.segment_wall_time = loop.wall_time;
  outcome.wall_time = rec.earlier_wall_time + loop.wall_time;
  outcome.segments = rec.earlier_segments + 1;
  outcome.builds = builds_with(rec, run_key.build);
  outcome.thread_counts = loop.thread_counts;
  const bool wrote_checkpoint = loop.wrote_checkpoint;
  const auto frame_at = [&](double t) { return orbital_frame_at(orbit, cfg.planet, t); };

  // Fragments at the end time.
  outcome.end = sim.time();
  const OrbitalFrame frame = frame_at(outcome.end);
  FragmentCatalogue cat = find_fragments(sim.particles(), cfg.fragments, frame, constants::G * star_mass);
  sample_exposure(sim.particles(), cat.particle_fragment, outcome.end, rec.exposure);
  assign_exposure_times(cat, sim.particles(), rec.exposure);
  if (!rec.series.count("time") || rec.series["time"].back() < outcome.end)
    record_diagnostics(sim, orbit, cfg.fragments.link_fraction, rec);

  write_dem_artifact(out, cfg, sim, cat, rec, frame, agg, body_mass, outcome);
  snapshots.finish(outcome.end);
  log_fragment_summary(cat.fragments, cfg, body_mass, sim.step_count(), outcome.wall_time, outcome.segments);

  // A finished run has no use for its checkpoint (the artifact cache takes over).
  if (wrote_checkpoint || resumed) remove_checkpoint_file(checkpoint);
}

// The time a particle state was taken: `time` of a snapshot or checkpoint, `end_time`
// of dem.h5.
double state_time(const ArtifactReader& r) {
  if (r.has_attribute("/", attr::state_time.name)) return r.attribute_double("/", attr::state_time.name);
  if (r.has_attribute("/", attr::end_time.name)) return r.attribute_double("/", attr::end_time.name);
  throw ArtifactError(r.path().string() + ": neither a 'time' nor an 'end_time' attribute (not a flyby state)");
}

}  // namespace

std::unique_ptr<tidalfrag::Stage> make_flyby_stage() { return std::make_unique<FlybyStage>(); }

std::size_t write_fragments_of_state(const FlybyConfig& cfg, const fs::path& state, const fs::path& out_path) {
  ArtifactReader r(state);
  const std::string schema = r.has_attribute("/", "schema_name") ? r.schema_name() : "";
  if (schema != dem_artifact::snapshot_schema().name && schema != dem_artifact::schema().name &&
      schema != dem_artifact::checkpoint_schema().name)
    throw ArtifactError(state.string() + ": schema '" + schema + "' holds no flyby state; give a snapshot (" +
                        dem_artifact::snapshot_schema().name + "), a flyby checkpoint (flyby_checkpoint/simulation.h5) or dem.h5");
  const ParticleArrays p = read_particle_state(r, "particles");
  const double t = state_time(r);
  const double body_mass = p.total_mass();
  const KeplerOrbit orbit = make_reference_orbit(cfg.star.mass, body_mass, cfg.orbit.periastron_distance,
                                                 cfg.orbit.eccentricity);
  const OrbitalFrame frame = orbital_frame_at(orbit, cfg.planet, t);
  const FragmentCatalogue cat = find_fragments(p, cfg.fragments, frame, constants::G * cfg.star.mass);

  Provenance prov;
  prov.schema_name = dem_artifact::fragments_schema().name;
  prov.resolved_scene_yaml = cfg.resolved;
  ArtifactWriter out(out_path, prov);
  write_particles(out, p);
  write(out, dem_artifact::particle_fragment, cat.particle_fragment);
  write_fragment_table(out, cat.fragments, ExposureColumn::left_out);
  write_attribute(out, attr::source, state.string());
  write_attribute(out, attr::source_schema, schema);
  write_attribute(out, attr::state_time, t);
  write_orbit_and_rule_attributes(out, cfg);
  write_attribute(out, attr::body_mass, body_mass);
  write_attribute(out, attr::reference_energy, frame.reference_energy);
  out.commit();
  return cat.fragments.size();
}

}  // namespace tidalfrag::dem
