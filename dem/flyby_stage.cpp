#include "dem/flyby_stage.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/hash.hpp"
#include "core/log.hpp"
#include "core/safe_file.hpp"
#include "core/version.hpp"
#include "dem/aggregate_io.hpp"
#include "dem/flyby_convergence.hpp"
#include "dem/flyby_record.hpp"
#include "dem/fragments.hpp"
#include "dem/initial_spin.hpp"
#include "dem/material.hpp"
#include "dem/relax.hpp"
#include "dem/simulation.hpp"
#include "dem/tidal_field.hpp"

namespace tidalfrag::dem {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Effects handled by this stage on top of the engine's (engine_effect_names()).
const std::vector<std::string> kStageEffects = {"stellar_tide", "sintering", "planet"};

std::vector<std::string> known_effects() {
  std::vector<std::string> all = engine_effect_names();
  all.insert(all.end(), kStageEffects.begin(), kStageEffects.end());
  return all;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// --- configuration -----------------------------------------------------------------

struct FlybyConfig {
  std::vector<std::string> effects;
  MaterialParameters material;
  SimulationOptions integration;
  std::optional<double> start_time;   // s since periastron; default from the tidal onset
  double start_tidal_fraction = 0.01;
  double end_time = constants::day;    // s since periastron (the cap with end_time: converged)
  bool end_converged = false;          // end_time: converged (dem/flyby_convergence.hpp)
  ConvergenceOptions convergence;
  bool sintering = false;
  double sintering_time = 3.0 * constants::hour;
  double sintering_cohesion = 400.0;   // c_p (Pa), paper: C = 5.2 Pa
  PlanetPotential planet;
  FragmentOptions fragments;
  std::int64_t fragment_min_spheres = kDefaultFragmentMinSpheres;  // core/fragment_rule.hpp
  double statistics_min_mass = 1e6;    // kg, the paper's Fig. 1-2 threshold (log summary only)
  std::vector<double> snapshot_times;  // s since periastron
  bool checkpoints = true;
  double checkpoint_interval = 0.0;    // simulated s between checkpoints; 0 = only by wall time
  double checkpoint_wall_interval = 1800.0;  // wall s between checkpoints
  bool resume = true;
  double exposure_interval = 1800.0;   // simulated s between surface-exposure samples
  double diagnostic_interval = 0.0;    // simulated s; 0 = (end - start) / 200
  double progress_interval = 10.0;     // wall s between plain progress lines
  bool relax = true;                   // settle at the flyby's k_N first (dem/relax.hpp)
  SettleCriterion relax_criterion;
  std::optional<SpinVector> initial_spin;  // rigid rotation at the start (dem/initial_spin.hpp)
  HostStar star;
  OrbitSpec orbit;
  std::string resolved;                // resolved section YAML, for the checkpoint key
};

// end_time: a time since periastron, or `converged` with a `convergence:` section.
void read_end_time(ConfigNode& node, FlybyConfig& c) {
  if (node.has("end_time") && node.string("end_time", std::string()) == "converged") {
    c.end_converged = true;
    c.convergence = read_convergence_options(node.child("convergence"));
    c.end_time = c.convergence.max_time;
    return;
  }
  c.end_time = node.quantity("end_time", dim::time, constants::day);
  if (node.has("convergence")) node.fail("convergence", "given, but end_time is not 'converged'");
}

FlybyConfig read_flyby_config(ConfigNode node, const SceneHeader& scene) {
  FlybyConfig c;
  c.star = scene.star;
  c.orbit = scene.orbit;
  c.effects = node.string_list("effects",
                               std::vector<std::string>{"self_gravity", "friction", "rolling",
                                                        "twisting", "stellar_tide"},
                               known_effects());
  const auto has = [&](const std::string& e) { return contains(c.effects, e); };
  c.material = read_material(node.child("material"));
  c.integration = read_integration(node.child("integration"), c.effects);

  if (node.has("start_time")) c.start_time = node.quantity("start_time", dim::time);
  c.start_tidal_fraction =
      node.quantity("start_tidal_fraction", dim::dimensionless, 0.01, Range::open(0.0, 1.0));
  read_end_time(node, c);
  c.relax_criterion = read_settle_criterion(node.child("relax"), &c.relax);
  c.initial_spin = read_initial_spin(node.child("initial_spin"));
  if (c.start_time && !(*c.start_time < c.end_time))
    node.fail("end_time", "must be later than start_time (" + fmt(*c.start_time) + " s)");

  c.sintering = has("sintering");
  if (!c.sintering && node.has("sintering"))
    node.fail("sintering", "given, but 'sintering' is not in flyby.effects");
  if (c.sintering) {
    ConfigNode s = node.child("sintering");
    c.sintering_time = s.quantity("time", dim::time, 3.0 * constants::hour);
    std::string preset = s.string("cohesion_preset", std::string("C5.2"), cohesion_preset_names());
    c.sintering_cohesion = s.quantity("cohesion", dim::pressure, cohesion_preset(preset),
                                      Range::positive());
  }
  if (!has("planet") && node.has("planet"))
    node.fail("planet", "given, but 'planet' is not in flyby.effects");
  if (has("planet")) {
    ConfigNode pl = node.child("planet");
    c.planet.mass = pl.quantity("mass", dim::mass, constants::M_jupiter, Range::positive());
    c.planet.semi_major_axis =
        pl.quantity("semi_major_axis", dim::length, 5.2 * constants::AU, Range::positive());
  }

  ConfigNode f = node.child("fragments");
  c.fragments.link_fraction =
      f.quantity("link_fraction", dim::dimensionless, 0.02, Range::closed(0.0, 1.0));
  c.fragments.merge_bound = f.boolean("merge_bound", false);
  c.statistics_min_mass = f.quantity("statistics_min_mass", dim::mass, 1e6, Range::nonnegative());
  c.fragment_min_spheres = f.integer("min_spheres", static_cast<long long>(kDefaultFragmentMinSpheres), 1, 1000000000);

  ConfigNode snap = node.child("snapshots");
  c.snapshot_times = snap.quantity_list("times", dim::time, std::vector<double>{});
  std::sort(c.snapshot_times.begin(), c.snapshot_times.end());
  // A snapshot outside the run would silently never be written.
  for (double t : c.snapshot_times) {
    if (t > c.end_time)
      snap.fail("times", "snapshot time " + fmt(t) + " s is after end_time " + fmt(c.end_time) +
                             " s; allowed: times within the run (seconds since periastron)");
    if (c.start_time && t < *c.start_time)
      snap.fail("times", "snapshot time " + fmt(t) + " s is before start_time " + fmt(*c.start_time) +
                             " s; allowed: times within the run (seconds since periastron)");
  }

  ConfigNode ck = node.child("checkpoint");
  c.checkpoints = ck.boolean("enabled", true);
  c.checkpoint_interval = ck.quantity("interval", dim::time, 0.0, Range::nonnegative());
  c.checkpoint_wall_interval =
      ck.quantity("wall_interval", dim::time, 1800.0, Range::positive());
  c.resume = ck.boolean("resume", true);

  c.exposure_interval = node.quantity("exposure_interval", dim::time, 1800.0, Range::positive());
  c.diagnostic_interval =
      node.quantity("diagnostic_interval", dim::time, 0.0, Range::nonnegative());
  c.progress_interval = node.quantity("progress_interval", dim::time, 10.0, Range::positive());
  c.resolved = node.resolved_yaml();
  return c;
}

// --- signals -----------------------------------------------------------------------

volatile std::sig_atomic_t g_pending_signal = 0;
extern "C" void flyby_signal_handler(int signal) { g_pending_signal = signal; }

// Catches SIGINT/SIGTERM for the lifetime of the run so a checkpoint can be written,
// and restores the previous handlers afterwards.
class SignalGuard {
 public:
  SignalGuard() {
    g_pending_signal = 0;
    previous_int_ = std::signal(SIGINT, flyby_signal_handler);
    previous_term_ = std::signal(SIGTERM, flyby_signal_handler);
  }
  ~SignalGuard() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
  int pending() const { return g_pending_signal; }

 private:
  using Handler = void (*)(int);
  Handler previous_int_ = SIG_DFL;
  Handler previous_term_ = SIG_DFL;
};

// --- particle I/O --------------------------------------------------------------------

Matrix columns(const std::vector<double>& a, const std::vector<double>& b,
               const std::vector<double>& c) {
  return stack_columns(a, b, c);
}

void write_particles(ArtifactWriter& w, const std::string& group, const ParticleArrays& p) {
  w.write_matrix(group + "/position", columns(p.x, p.y, p.z), "m",
                 "position relative to the reference centre of mass (N x 3)");
  w.write_matrix(group + "/velocity", columns(p.vx, p.vy, p.vz), "m/s",
                 "velocity relative to the reference orbit (N x 3)");
  w.write_matrix(group + "/spin", columns(p.wx, p.wy, p.wz), "rad/s", "angular velocity (N x 3)");
  w.write(group + "/radius", p.radius, "m", "sphere radius");
  w.write(group + "/mass", p.mass, "kg", "sphere mass");
}

// --- run-time records (kept in the checkpoint state so a resume is exact) -----------

struct RunRecord {
  std::vector<double> exposure;  // per particle: first time on a surface (NaN: not yet)
  double next_exposure = 0.0;
  double next_diagnostic = 0.0;
  SeriesColumns series;                 // diagnostics time series (dem/flyby_record.hpp)
  std::map<std::string, double> start;  // the settled start (start_values), kept for dem.h5
  std::string relax_stop_reason;        // "levelled", "cap", or empty without a relax
  std::vector<double> convergence;      // ConvergenceTracker::state() (end_time: converged)
};

void write_start_record(ArtifactWriter& w, const RunRecord& rec) {
  write_start_values(w, rec.start);
  if (!rec.relax_stop_reason.empty()) w.set_attribute("/", "relax_stop_reason", rec.relax_stop_reason);
}

void write_convergence_state(ArtifactWriter& w, const RunRecord& rec) {
  if (!rec.convergence.empty())
    w.write("convergence_state", rec.convergence, "1",
        "ConvergenceTracker state (resumes end_time: converged)");
}

void read_start_record(const ArtifactReader& r, RunRecord& rec) {
  rec.start = read_start_values(r);
  if (r.has_attribute("/", "relax_stop_reason")) rec.relax_stop_reason = r.attribute("/", "relax_stop_reason");
}

void record_diagnostics(const Simulation& sim, const KeplerOrbit& orbit, double link_fraction,
                        RunRecord& rec) {
  const Diagnostics d = sim.diagnostics();
  const auto labels = touching_groups(sim.particles(), link_fraction);
  const auto groups = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
  append_sample(DiagnosticSample{d, orbit.distance_at(sim.time()), static_cast<double>(groups)}, rec.series);
}

void sample_exposure(const ParticleArrays& p, const std::vector<std::int64_t>& labels, double t,
                     std::vector<double>& exposure) {
  const std::size_t n_groups =
      labels.empty() ? 0 : static_cast<std::size_t>(*std::max_element(labels.begin(), labels.end()) + 1);
  const std::vector<char> surface = surface_particles(p, labels, n_groups);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (surface[i] && std::isnan(exposure[i])) exposure[i] = t;
}

// --- checkpoints ---------------------------------------------------------------------

struct CheckpointFiles {
  fs::path simulation, state;
};

CheckpointFiles checkpoint_files(const fs::path& output_dir) {
  return {output_dir / "flyby_checkpoint" / "simulation.h5",
          output_dir / "flyby_checkpoint" / "state.h5"};
}

constexpr const char* kStateSchema = "tidalfrag.flyby_checkpoint_state";

void remove_checkpoint_files(const CheckpointFiles& files) {
  const fs::path dir = files.simulation.parent_path();
  std::error_code ec;
  if (fs::is_symlink(dir, ec) || !fs::is_directory(fs::symlink_status(dir, ec))) return;
  for (const auto& f : {files.simulation, files.state}) ::unlink(f.c_str());
  ::rmdir(dir.c_str());  // fails, harmlessly, when anything else is in it
}

void write_checkpoint(const Simulation& sim, const RunRecord& rec, const std::string& key,
                      const CheckpointFiles& files) {
  const fs::path dir = files.simulation.parent_path();
  create_directories_no_symlinks(dir.parent_path(), dir.filename());  // never into a linked folder
  sim.write_checkpoint(files.simulation);
  Provenance prov;
  prov.schema_name = kStateSchema;
  ArtifactWriter w(files.state, prov);
  w.set_attribute("/", "run_key", key);
  w.set_attribute("/", "steps", static_cast<std::int64_t>(sim.step_count()), "1");
  w.set_attribute("/", "time", sim.time(), "s");
  w.set_attribute("/", "next_exposure", rec.next_exposure, "s");
  w.set_attribute("/", "next_diagnostic", rec.next_diagnostic, "s");
  w.write("exposure", rec.exposure, "s", "first time each particle was on a surface (NaN: not yet)");
  write_series(w, "series", rec.series);
  write_start_record(w, rec);
  write_convergence_state(w, rec);
  w.commit();
}

// The saved record if the checkpoint belongs to this very run (same scene section,
// orbit, star and aggregate), otherwise nothing (and the reason is logged).
std::optional<RunRecord> read_checkpoint_state(const CheckpointFiles& files, const std::string& key,
                                               std::uint64_t* steps) {
  if (!fs::exists(files.simulation) || !fs::exists(files.state)) return std::nullopt;
  try {
    ArtifactReader r(files.state, kStateSchema, 1);
    if (r.attribute("/", "run_key") != key) {
      log::warn("flyby: ignoring checkpoint " + files.simulation.string() +
                ": it was written for a different scene or aggregate");
      return std::nullopt;
    }
    RunRecord rec;
    *steps = static_cast<std::uint64_t>(r.attribute_double("/", "steps"));
    rec.next_exposure = r.attribute_double("/", "next_exposure");
    rec.next_diagnostic = r.attribute_double("/", "next_diagnostic");
    rec.exposure = r.read_doubles("exposure");
    rec.series = read_series(r, "series");
    read_start_record(r, rec);
    if (r.has("convergence_state")) rec.convergence = r.read_doubles("convergence_state");
    return rec;
  } catch (const std::exception& e) {
    log::warn("flyby: ignoring unreadable checkpoint state " + files.state.string() + ": " + e.what());
    return std::nullopt;
  }
}

// --- snapshots and the XDMF sidecar ----------------------------------------------------

struct SnapshotEntry {
  double time;
  std::string file;  // relative to the output directory
  std::size_t count;
};

void write_snapshot(const fs::path& path, const ParticleArrays& p,
                    const std::vector<std::int64_t>& labels, double t) {
  create_directories_no_symlinks(path.parent_path().parent_path(), path.parent_path().filename());
  Provenance prov;
  prov.schema_name = "tidalfrag.dem_snapshot";
  ArtifactWriter w(path, prov);
  write_particles(w, "particles", p);
  w.write("particles/fragment", labels, "1", "touching group (friends-of-friends, no merging)");
  w.set_attribute("/", "time", t, "s");
  w.commit();
}

// Temporal collection of point clouds that ParaView's XDMF reader opens.
void write_xdmf(const fs::path& path, const std::vector<SnapshotEntry>& entries) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
       "<Xdmf Version=\"3.0\">\n <Domain>\n"
       "  <Grid Name=\"flyby\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries) {
    const std::string n = std::to_string(e.count);
    auto item = [&](const std::string& dims, const std::string& type, const std::string& dataset) {
      return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type +
             "\" Precision=\"8\" Format=\"HDF\">" + e.file + ":" + dataset + "</DataItem>";
    };
    x << "   <Grid Name=\"t=" << fmt(e.time, 8) << " s\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << fmt(e.time, 12) << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">" << item(n + " 3", "Float", "/particles/position")
      << "</Geometry>\n"
      << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">"
      << item(n, "Float", "/particles/radius") << "</Attribute>\n"
      << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
      << item(n + " 3", "Float", "/particles/velocity") << "</Attribute>\n"
      << "    <Attribute Name=\"fragment\" AttributeType=\"Scalar\" Center=\"Node\">"
      << item(n, "Int", "/particles/fragment") << "</Attribute>\n"
      << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  replace_file_atomically(path, x.str());  // unpredictable exclusive temporary, never through a link
}

// The time a snapshot was taken (its `time` attribute: the step that reached the
// nominal time), for the XDMF after a resume; `nominal` if it cannot be read.
double snapshot_time(const fs::path& path, double nominal) {
  try {
    ArtifactReader r(path, "tidalfrag.dem_snapshot", 1);
    return r.attribute_double("/", "time");
  } catch (const std::exception&) {
    return nominal;
  }
}

std::string snapshot_name(std::size_t index) {
  std::ostringstream s;
  s << "dem_snapshots/snapshot_";
  s.width(4);
  s.fill('0');
  s << index << ".h5";
  return s.str();
}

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
                          double body_mass, std::uint64_t steps, double wall_total) {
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
  log::info("flyby: " + std::to_string(counted) + " fragments of >= " +
            std::to_string(cfg.fragment_min_spheres) + " spheres (" + std::to_string(big) + " >= " +
            fmt(cfg.statistics_min_mass) + " kg, " + std::to_string(escaping) + " escaping) and " +
            std::to_string(below) + " smaller groups; largest " +
            fmt(fragments.front().body.mass / body_mass, 4) + " of the mass; " + std::to_string(steps) +
            " steps in " + format_duration(wall_total));
}

// Start where the tide reaches start_tidal_fraction of the surface gravity, or the
// scene's start_time.
double flyby_start_time(const FlybyConfig& cfg, const KeplerOrbit& orbit, double star_mass, double body_mass,
                        double body_radius, bool warn) {
  if (cfg.start_time) return *cfg.start_time;
  double d = tidal_onset_distance(star_mass, body_mass, body_radius, cfg.start_tidal_fraction);
  if (d <= orbit.periastron_distance()) {
    if (warn)
      log::warn("flyby: the tide never reaches " + fmt(cfg.start_tidal_fraction) +
                " of the surface gravity on this orbit; starting at periastron");
    d = orbit.periastron_distance();
  }
  if (orbit.eccentricity() < 1.0) d = std::min(d, orbit.semi_major_axis() * (1.0 + orbit.eccentricity()));
  return -orbit.time_at_distance(d);
}

// --- the stage -----------------------------------------------------------------------

class FlybyStage final : public Stage {
 public:
  std::string name() const override { return "flyby"; }
  std::string description() const override {
    return "DEM tidal flyby of the rubble pile past the star, sintering, fragment statistics";
  }
  std::string artifact() const override { return "dem"; }
  std::vector<std::string> inputs() const override { return {"aggregate"}; }
  std::vector<std::string> sections() const override { return {"flyby"}; }
  std::vector<std::string> effects() const override { return known_effects(); }

  void configure(ConfigNode& root, const SceneHeader& scene) override {
    config_ = read_flyby_config(root.child("flyby"), scene);
  }

  // Memory and work before the run: the pile's size, and its steps from the contact time
  // the material gives this pile (the same resolution the run makes). Throughput taken as
  // 1e6 particle-steps per core-second, about what bench_dem measures on a jammed
  // 20,000-sphere pile (docs/performance.md); an order-of-magnitude guard, not an ETA.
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
    // The engine's own limit (leapfrog on the stiffest pair), checked here so that
    // `validate` finds it on an existing pile, not only the run after the aggregate.
    if (cfg.integration.time_step > 0.5 * m.contact_time)
      throw ConfigError(context.scene ? context.scene->file : std::string("scene"), 0, 0,
                        "flyby.integration.time_step",
                        "time step " + fmt(cfg.integration.time_step) + " s is more than half the contact time " +
                            fmt(m.contact_time) + " s of this pile's lightest pair (k_N " + fmt(m.k_N) +
                            " N/m, " + input->second.string() + "); allowed: at most " + fmt(0.5 * m.contact_time) +
                            " s, or 0 (contact time / steps_per_contact)");
    const double dt = cfg.integration.time_step > 0.0 ? cfg.integration.time_step
                                                       : m.contact_time / cfg.integration.steps_per_contact;
    double steps = std::max(0.0, cfg.end_time - start) / dt;
    if (cfg.relax) steps += cfg.relax_criterion.max_contact_times * m.contact_time / dt;
    e.memory_bytes = 1200.0 * n + 64.0 * 1048576.0;
    e.key = "the pile's size (inputs.aggregate or aggregate.count)";
    e.detail = fmt(n) + " spheres x ~1.2 KB";
    constexpr double particle_steps_per_core_second = 1e6;
    e.cpu_seconds = steps * n / particle_steps_per_core_second;
    e.work_keys = "flyby.material.max_overlap_fraction (or k_N), flyby.integration.time_step, flyby.end_time";
    e.work_detail = fmt(n) + " spheres x " + fmt(steps) + " steps of " + fmt(dt) + " s (contact time " +
                    fmt(m.contact_time) + " s, k_N " + fmt(m.k_N) + " N/m) at ~1e6 particle-steps per core-second";
    return e;
  }

  void run(const StageContext& context, ArtifactWriter& out) override;

 private:
  std::optional<FlybyConfig> config_;
};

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
    throw std::runtime_error("flyby: start time " + fmt(start) + " s is not before end_time " +
                             fmt(cfg.end_time) + " s (times are seconds since periastron)");

  if (!cfg.snapshot_times.empty() && cfg.snapshot_times.front() < start)
    throw ConfigError(context.scene ? context.scene->file : std::string("scene"), 0, 0, "flyby.snapshots.times",
                      "snapshot time " + fmt(cfg.snapshot_times.front()) + " s is before the flyby starts (t = " +
                          fmt(start) + " s, where the tide reaches start_tidal_fraction); allowed: times within "
                          "the run, or set flyby.start_time");
  SimulationOptions options = cfg.integration;
  options.threads = context.threads;
  options.start_time = start;
  MaterialParameters material = cfg.material;

  std::ostringstream key_text;
  key_text.precision(17);
  key_text << "code " << kSoftwareVersion << "+" << kGitCommit << "|";  // never resume another build's state
  key_text << cfg.resolved << "|star " << star_mass << "|orbit " << cfg.orbit.periastron_distance
           << " " << cfg.orbit.eccentricity << "|aggregate " << agg.hash << " " << n << " "
           << body_mass;
  const std::string run_key = content_hash(key_text.str());
  const CheckpointFiles files = checkpoint_files(context.output_dir);

  std::vector<std::shared_ptr<const ExternalField>> fields;
  if (contains(cfg.effects, "stellar_tide")) fields.push_back(std::make_shared<StellarTide>(star_mass, orbit));

  // Resume from the last checkpoint of this run, if any.
  std::optional<Simulation> sim;
  RunRecord rec;
  bool resumed = false;
  if (cfg.resume) {
    std::uint64_t saved_steps = 0;
    if (auto saved = read_checkpoint_state(files, run_key, &saved_steps)) {
      Simulation restored = Simulation::read_checkpoint(files.simulation, material, options, fields);
      if (restored.step_count() == saved_steps && saved->exposure.size() == n) {
        sim.emplace(std::move(restored));
        rec = std::move(*saved);
        resumed = true;
        log::info("flyby: resuming from " + files.simulation.string() + " at t = " +
                  fmt(sim->time() / constants::hour, 4) + " h (step " +
                  std::to_string(sim->step_count()) + ")");
      } else {
        log::warn("flyby: checkpoint and its state disagree; starting afresh");
      }
    }
  }
  bool fields_attached = resumed;
  if (!sim) {
    if (cfg.relax) {
      // The aggregate was settled with a softer spring (dem/relax.hpp); no tide yet.
      // The flyby starts from the settled pile with its contact histories.
      const SettledStart settled =
          settle_for_flyby(std::move(agg.particles), material, options, cfg.relax_criterion);
      const StartReport& s = settled.report;
      rec.start = start_values(s);
      rec.relax_stop_reason = s.stop_reason;
      log::info("flyby: settled the pile at k_N = " + fmt(settled.k_N) + " N/m for " + fmt(s.duration) +
                " s (" + fmt(s.contact_times, 4) + " contact times, " + std::to_string(s.steps) + " steps, " +
                s.stop_reason + "): coordination " + fmt(s.stored_coordination) + " -> " + fmt(s.coordination) +
                ", max overlap " + fmt(100 * s.max_overlap) + "%, K/|U| " + fmt(s.kinetic_to_potential) +
                ", radius change " + fmt(s.radius_change) + ", " + std::to_string(s.histories) +
                " contact histories kept");
      sim.emplace(simulation_from_start(settled, material, options, fields));
      fields_attached = true;
    } else {
      sim.emplace(agg.particles, material, options);
    }
    if (cfg.initial_spin) {
      // After the settle, so the pile starts rigidly rotating with its contacts intact.
      sim->edit_particles([&](ParticleArrays& p) { set_rigid_rotation(p, *cfg.initial_spin); });
      const auto& w = *cfg.initial_spin;
      log::info("flyby: initial rigid spin (" + fmt(w[0]) + ", " + fmt(w[1]) + ", " + fmt(w[2]) +
                ") rad/s, period " + fmt(2 * constants::pi / std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) /
                                             constants::hour, 4) + " h");
    }
    rec.exposure.assign(n, kNaN);
    rec.next_exposure = start;
    rec.next_diagnostic = start;
  }
  if (!fields_attached)
    for (const auto& f : fields) sim->add_external_field(f);

  const double end = cfg.end_time;
  const double diag_interval =
      cfg.diagnostic_interval > 0.0 ? cfg.diagnostic_interval : (end - start) / 200.0;
  bool sintered = cfg.sintering && sim->time() >= cfg.sintering_time;
  const auto sinter_now = [&] {
    sim->set_cohesion(cfg.sintering_cohesion);
    sintered = true;
    log::info("flyby: sintering at t = " + fmt(sim->time() / constants::hour, 4) +
              " h: cohesion c_p = " + fmt(cfg.sintering_cohesion) + " Pa");
  };
  if (cfg.sintering && !resumed && sim->time() >= cfg.sintering_time) sinter_now();

  std::vector<SnapshotEntry> snapshots;
  std::size_t next_snapshot = 0;
  for (; next_snapshot < cfg.snapshot_times.size(); ++next_snapshot) {
    if (cfg.snapshot_times[next_snapshot] > sim->time()) break;
    if (resumed && fs::exists(context.output_dir / snapshot_name(next_snapshot)))
      snapshots.push_back({snapshot_time(context.output_dir / snapshot_name(next_snapshot),
                                        cfg.snapshot_times[next_snapshot]),
                           snapshot_name(next_snapshot), n});
  }
  const fs::path xdmf = context.output_dir / "dem_snapshots.xdmf";

  // Events due at the current time; run after every step so a checkpoint written
  // afterwards captures them, and a resume continues with the same sequence.
  bool wrote_checkpoint = false;  // the checkpoint files are this run's to remove at the end
  const auto process_events = [&] {
    const double t = sim->time();
    if (cfg.sintering && !sintered && t >= cfg.sintering_time) sinter_now();
    if (t >= rec.next_exposure) {
      sample_exposure(sim->particles(), touching_groups(sim->particles(), cfg.fragments.link_fraction),
                      t, rec.exposure);
      while (rec.next_exposure <= t) rec.next_exposure += cfg.exposure_interval;
    }
    if (t >= rec.next_diagnostic) {
      record_diagnostics(*sim, orbit, cfg.fragments.link_fraction, rec);
      while (rec.next_diagnostic <= t) rec.next_diagnostic += diag_interval;
    }
    while (next_snapshot < cfg.snapshot_times.size() && t >= cfg.snapshot_times[next_snapshot]) {
      const std::string file = snapshot_name(next_snapshot);
      write_snapshot(context.output_dir / file, sim->particles(),
                     touching_groups(sim->particles(), cfg.fragments.link_fraction), t);
      snapshots.push_back({t, file, n});
      write_xdmf(xdmf, snapshots);
      ++next_snapshot;
    }
  };
  if (!resumed) process_events();

  // end_time: converged (dem/flyby_convergence.hpp): the fragment table is compared
  // every check_interval; the run stops once it has not changed for the window.
  const auto frame_at = [&](double t) {
    OrbitalFrame f;
    f.reference = orbit.state_at(t);
    f.gravitational_parameter = orbit.gravitational_parameter();
    f.reference_energy = orbit.specific_energy();
    f.planet = cfg.planet;
    return f;
  };
  ConvergenceTracker convergence(cfg.convergence);
  if (cfg.end_converged) {
    if (!rec.convergence.empty()) convergence.restore(rec.convergence);
    else convergence.set_next_check(std::max(sim->time(), cfg.convergence.after));
  }
  std::string stop_reason = cfg.end_converged ? "cap" : "end_time";
  const auto converged_now = [&] {
    const double t = sim->time();
    if (!cfg.end_converged || t < convergence.next_check()) return false;
    const FragmentCatalogue now = find_fragments(sim->particles(), cfg.fragments, frame_at(t), constants::G * star_mass);
    const bool done = convergence.check(t, fragment_signature(now, cfg.fragment_min_spheres));
    double next = convergence.next_check();
    while (next <= t) next += cfg.convergence.check_interval;
    convergence.set_next_check(next);
    rec.convergence = convergence.state();
    return done;
  };

  const SignalGuard signals;
  ProgressReporter progress("flyby", cfg.progress_interval);
  const auto wall_start = Clock::now();
  auto last_checkpoint_wall = wall_start;
  auto last_detail_wall = wall_start - std::chrono::hours(1);
  double next_checkpoint_time = cfg.checkpoint_interval > 0.0 ? sim->time() + cfg.checkpoint_interval : kInf;
  const std::uint64_t first_step = sim->step_count();
  const auto interval = static_cast<std::uint64_t>(std::max(1, options.gravity_interval));
  std::string detail;
  const auto progress_detail = [&](double t) {
    const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
    const double rate = wall > 0 ? static_cast<double>(sim->step_count() - first_step) / wall : 0.0;
    return "t=" + fmt(t / constants::hour, 4) + " h  r=" + fmt(orbit.distance_at(t), 3) +
           " m  contacts=" + std::to_string(sim->quick_diagnostics().contact_count) + "  " + fmt(rate, 3) +
           " steps/s";
  };

  while (sim->time() + 0.5 * sim->time_step() < end) {
    sim->step();
    process_events();
    const double t = sim->time();
    if (sim->step_count() % interval == 0 && converged_now()) {
      stop_reason = "converged";
      log::info("flyby: the fragment table has not changed since t = " +
                fmt(convergence.last_change() / constants::hour, 4) + " h; stopping at t = " +
                fmt(t / constants::hour, 4) + " h");
      break;
    }
    // Checkpoints only between gravity intervals, where a restart is exact.
    if (sim->step_count() % interval == 0) {
      const double wall_since = std::chrono::duration<double>(Clock::now() - last_checkpoint_wall).count();
      const bool due = t >= next_checkpoint_time || wall_since >= cfg.checkpoint_wall_interval;
      if (signals.pending() != 0 || (cfg.checkpoints && due)) {
        write_checkpoint(*sim, rec, run_key, files);
        wrote_checkpoint = true;
        last_checkpoint_wall = Clock::now();
        while (next_checkpoint_time <= t) next_checkpoint_time += cfg.checkpoint_interval;
      }
      if (signals.pending() != 0)
        throw std::runtime_error("flyby: interrupted by signal " + std::to_string(signals.pending()) +
                                 " at t = " + fmt(t / constants::hour, 5) + " h; checkpoint written to " +
                                 files.simulation.string() + "; run the scene again to resume");
    }
    if ((sim->step_count() & 63u) == 0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_detail_wall).count() >= 1.0) {
        detail = progress_detail(t);
        last_detail_wall = now;
      }
      progress.update((t - start) / (end - start), detail);
    }
  }
  const double wall_total = std::chrono::duration<double>(Clock::now() - wall_start).count();
  progress.finish(progress_detail(sim->time()));  // at the final time, not the last update's

  // Fragments at the end time.
  const double t_end = sim->time();
  const ParticleArrays& p = sim->particles();
  const OrbitalFrame frame = frame_at(t_end);
  FragmentCatalogue cat = find_fragments(p, cfg.fragments, frame, constants::G * star_mass);
  sample_exposure(p, cat.particle_fragment, t_end, rec.exposure);
  {
    const std::vector<char> surface = surface_particles(p, cat.particle_fragment, cat.fragments.size());
    std::vector<std::vector<double>> times(cat.fragments.size());
    for (std::size_t i = 0; i < n; ++i)
      if (surface[i]) times[static_cast<std::size_t>(cat.particle_fragment[i])].push_back(rec.exposure[i]);
    for (std::size_t k = 0; k < cat.fragments.size(); ++k) cat.fragments[k].exposure_time = median(times[k]);
  }
  if (!rec.series.count("time") || rec.series["time"].back() < t_end)
    record_diagnostics(*sim, orbit, cfg.fragments.link_fraction, rec);

  // dem.h5 (docs/artifacts.md).
  write_particles(out, "particles", p);
  out.write("particles/fragment", cat.particle_fragment, "1",
            "fragment id (row of fragments/), 0 = the largest");
  out.write("particles/exposure_time", rec.exposure, "s",
            "time since periastron at which the particle was first on a surface");
  write_fragment_table(out, cat.fragments);
  out.write("fragments/parent_surface", parent_surface_flags(cat.fragments, start), "1",
            "1: the fragment's surface was already on the parent's surface at the flyby start "
            "(exposed since before the encounter; thermal exposure 'fragment' starts it at "
            "formation.start_time), 0: freshly exposed at exposure_time");
  write_series(out, "diagnostics", rec.series);
  out.set_attribute("/", "star_mass", star_mass, "kg");
  out.set_attribute("/", "periastron_distance", cfg.orbit.periastron_distance, "m");
  out.set_attribute("/", "eccentricity", cfg.orbit.eccentricity, "1");
  out.set_attribute("/", "end_time", t_end, "s");
  out.set_attribute("/", "stop_reason", stop_reason);
  if (cfg.end_converged) {
    out.set_attribute("/", "convergence_last_change", convergence.last_change(), "s");
    out.set_attribute("/", "convergence_window", cfg.convergence.window, "s");
    out.set_attribute("/", "convergence_max_time", cfg.convergence.max_time, "s");
    out.set_attribute("/", "convergence_checks", static_cast<std::int64_t>(convergence.checks()), "1");
  }
  out.set_attribute("/", "start_time", start, "s");
  out.set_attribute("/", "reference_energy", frame.reference_energy, "J/kg");
  out.set_attribute("/", "reference_gravitational_parameter", frame.gravitational_parameter, "m^3/s^2");
  out.set_attribute("/", "body_mass", body_mass, "kg");
  out.set_attribute("/", "body_radius", agg.body_radius, "m");
  out.set_attribute("/", "bulk_density", agg.bulk_density, "kg/m^3");
  out.set_attribute("/", "time_step", sim->time_step(), "s");
  out.set_attribute("/", "steps", static_cast<std::int64_t>(sim->step_count()), "1");
  out.set_attribute("/", "k_N", sim->material().k_N, "N/m");
  out.set_attribute("/", "impact_speed", sim->material().impact_speed, "m/s");
  write_start_record(out, rec);
  if (cfg.initial_spin)
    out.write("initial_spin", std::vector<double>(cfg.initial_spin->begin(), cfg.initial_spin->end()), "rad/s",
              "angular velocity of the rigid rotation the pile started with (flyby.initial_spin)");
  out.set_attribute("/", "link_fraction", cfg.fragments.link_fraction, "1");
  out.set_attribute("/", kFragmentMinSpheresAttribute, cfg.fragment_min_spheres, "1");
  out.set_attribute("/", "sintering_time", cfg.sintering ? cfg.sintering_time : kNaN, "s");
  out.set_attribute("/", "sintering_cohesion", cfg.sintering ? cfg.sintering_cohesion : 0.0, "Pa");
  out.set_attribute("/", "resumed", static_cast<std::int64_t>(resumed ? 1 : 0), "1");
  out.set_attribute("/", "wall_time", wall_total, "s");

  if (!snapshots.empty() || !cfg.snapshot_times.empty()) {
    snapshots.push_back({t_end, "dem.h5", n});  // the final state, once dem.h5 is committed
    write_xdmf(xdmf, snapshots);
  }

  log_fragment_summary(cat.fragments, cfg, body_mass, sim->step_count(), wall_total);

  // A finished run has no use for its checkpoint (the artifact cache takes over).
  // Only the two files the flyby writes there, and the folder if that leaves it empty;
  // a symlinked folder is left alone (unlink never follows, rmdir does not remove links).
  if (wrote_checkpoint || resumed) remove_checkpoint_files(files);
}

}  // namespace

std::unique_ptr<tidalfrag::Stage> make_flyby_stage() { return std::make_unique<FlybyStage>(); }

}  // namespace tidalfrag::dem
