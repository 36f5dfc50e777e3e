#include "dynamics/drift_stage.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/log.hpp"
#include "dynamics/drift_integrator.hpp"
#include "dynamics/drift_settings.hpp"
#include "dynamics/fragment_table.hpp"
#include "dynamics/gsl_handles.hpp"
#include "dynamics/population.hpp"
#include "dynamics/spin_timescales.hpp"
#include "dynamics/artifact_summaries.hpp"
#include "dynamics/schema/drift_artifact.hpp"

namespace tidalfrag::dynamics {

namespace {

using Ints = std::vector<std::int64_t>;

// The stage in one constant (core/stage.hpp): what the pipeline plans, caches, verifies
// and summarises it by.
const StageDescriptor& drift_descriptor() {
  static const StageDescriptor descriptor = [] {
    StageDescriptor s;
    s.name = "drift";
    s.description = "ISO drift to terminal speed (heating, gas drag, Alfven wing), spin time scales, population";
    s.artifact = "drift";
    s.optional_inputs = {"dem"};
    s.sections = {"drift"};
    s.effects = drift_effect_names();
    s.output = {&drift_artifact::schema(), &drift_summary};
    return s;
  }();
  return descriptor;
}

class DriftStage final : public Stage {
 public:
  const StageDescriptor& descriptor() const override { return drift_descriptor(); }

  void configure(ConfigNode& root, const SceneHeader& scene) override {
    settings_ = read_drift_settings(root.child("drift"));
    seed_ = static_cast<unsigned long>(scene.seed);
  }

  void run(const StageContext& context, ArtifactWriter& out) override;

 private:
  DriftSettings settings_;
  unsigned long seed_ = 1;
};

std::vector<FragmentRow> bodies_to_run(const DriftSettings& s, const StageContext& ctx) {
  if (s.body_from_dem) {
    const auto it = ctx.inputs.find("dem");
    if (it == ctx.inputs.end())
      ctx.scene_error("drift.body.source", "is 'dem' but no dem artifact is available; run the flyby stage "
                                           "first, give inputs.dem, or set drift.body.source: scene");
    auto rows = read_fragments(it->second, s.fragments);
    if (!s.initial_speed_from_dem)
      for (auto& r : rows) r.v_infinity = s.initial_speed;
    return rows;
  }
  FragmentRow r;
  r.a = s.semi_major_axis;
  r.b = s.intermediate_axis;
  r.c = s.semi_minor_axis;
  r.density = s.density;
  r.v_infinity = s.initial_speed;
  r.spin_period = s.spin_period;
  return {r};
}

// What the drift integration of the bodies gives, column by column (drift.h5 bodies/).
struct DriftColumns {
  std::vector<double> mass, v0, vfin, vterm, ttterm, vdrag, valf, period, harris, spin_down;
  Matrix speed, vdrag_phase, valf_phase, spin_phase;  // n_bodies x n_time, n_bodies x n_phases
  std::vector<PhaseSegment> history_of_first;         // the ISM history the first body flew
  long long total_steps = 0;
};

// Integrates every body through its ISM history and evaluates the closed forms per
// mechanism and phase.
DriftColumns drift_bodies(const DriftSettings& s, const std::vector<FragmentRow>& bodies,
                          const std::vector<double>& times, gsl_rng* history_rng) {
  const std::size_t nb = bodies.size(), np = s.phases.size(), nt = times.size();
  DriftColumns columns;
  columns.speed = Matrix{std::vector<double>(nb * nt), nb, nt};
  columns.vdrag_phase = Matrix{std::vector<double>(nb * np), nb, np};
  columns.valf_phase = Matrix{std::vector<double>(nb * np), nb, np};
  columns.spin_phase = Matrix{std::vector<double>(nb * np), nb, np};
  ProgressReporter progress("drift", 10.0);
  for (std::size_t i = 0; i < nb; ++i) {
    const auto& f = bodies[i];
    // The drift ODE uses a prolate body of semi-axes a, c (the paper's M = pi rho a c^2).
    const DriftBody body{f.a, f.c, f.density};
    try {
      validate(body, f.index < 0 ? std::string("drift.body") : "dem fragment " + std::to_string(f.index));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    const DriftProblem pb = make_drift_problem(s, body, f.v_infinity, s.age, history_rng);
    if (i == 0) columns.history_of_first = pb.history;
    const auto res = integrate_drift(pb, s.integrator, times, s.terminal_tolerance);
    columns.total_steps += res.steps;

    columns.mass.push_back(pb.body.mass());
    columns.v0.push_back(f.v_infinity);
    columns.vfin.push_back(res.final_speed);
    columns.vterm.push_back(res.reference_terminal_speed);
    columns.ttterm.push_back(res.time_to_terminal);
    for (std::size_t k = 0; k < nt; ++k) columns.speed.data[i * nt + k] = res.speed[k];

    // Closed forms per mechanism, in the residence-averaged medium and per phase,
    // whether or not the effect is switched on in the integration.
    const DriftEffects all{true, true, true};
    const auto mean = averaged_coefficients(pb.body, s.phases, s.drag_coefficient, all);
    const double g = s.heating.energy_gain_rate();
    columns.vdrag.push_back(combined_terminal_speed({mean.drag, 0.0}, g));
    columns.valf.push_back(combined_terminal_speed({0.0, mean.alfven}, g));
    double spin_rate = 0.0;  // residence-weighted 1/tau_omega
    for (std::size_t p = 0; p < np; ++p) {
      const auto& ph = s.phases[p];
      columns.vdrag_phase.data[i * np + p] =
          ph.number_density > 0 ? gas_drag_terminal_speed(pb.body, ph.number_density,
                                                          s.drag_coefficient, s.heating)
                                : std::numeric_limits<double>::infinity();
      columns.valf_phase.data[i * np + p] =
          ph.magnetic_field > 0
              ? alfven_terminal_speed(pb.body, ph.magnetic_field, ph.alfven_speed, s.heating)
              : std::numeric_limits<double>::infinity();
      const double tau = alfven_spin_down_time(pb.body, ph.magnetic_field, ph.alfven_speed,
                                               s.inclination);
      columns.spin_phase.data[i * np + p] = tau;
      if (std::isfinite(tau)) spin_rate += ph.residence_fraction / tau;
    }
    columns.spin_down.push_back(spin_rate > 0 ? 1.0 / spin_rate : std::numeric_limits<double>::infinity());
    columns.period.push_back(f.spin_period);
    columns.harris.push_back(f.spin_period > 0 && std::isfinite(f.spin_period)
                                 ? harris_damping_time(f.spin_period, f.a, f.b, f.c, s.damping_constant)
                                 : std::numeric_limits<double>::infinity());
    std::ostringstream detail;
    detail << i + 1 << "/" << nb << " bodies, v_final = " << res.final_speed / 1e3 << " km/s";
    progress.update(static_cast<double>(i + 1) / nb, detail.str());
  }
  progress.finish();
  return columns;
}

// The settings the run used: effects, ISM phases, the first body's history.
void write_drift_settings(ArtifactWriter& out, const DriftSettings& s, const DriftColumns& c) {
  const std::size_t np = s.phases.size();
  std::string effects;
  for (const auto& [on, n] : {std::pair{s.effects.galactic_heating, "galactic_heating"},
                              std::pair{s.effects.gas_drag, "gas_drag"},
                              std::pair{s.effects.alfven_wing, "alfven_wing"}})
    if (on) effects += (effects.empty() ? "" : ",") + std::string(n);
  out.set_attribute("/", "effects", effects);
  out.set_attribute("/", "ism_history", choice_name(s.history));
  out.set_attribute("/", "body_source", std::string(s.body_from_dem ? "dem" : "scene"));
  out.set_attribute("/", "stepper", s.integrator.stepper);
  out.set_attribute("/", "integrator_steps", static_cast<std::int64_t>(c.total_steps), "1");
  out.write_scalar(drift_artifact::age.name, s.age, drift_artifact::age.units, drift_artifact::age.description);
  out.write_scalar("stellar_dispersion_speed", s.heating.dispersion_speed, "m/s", "v_d0");
  out.write_scalar("heating_time", s.heating.heating_time, "s", "tau_d0");
  out.write_scalar(drift_artifact::stellar_dispersion_at_age.name, s.heating.dispersion_at(s.age),
                   drift_artifact::stellar_dispersion_at_age.units, drift_artifact::stellar_dispersion_at_age.description);
  out.write_scalar("terminal_tolerance", s.terminal_tolerance, "1",
                   "band |v/v_term - 1| that defines reaching terminal speed");

  std::vector<std::string> names;
  std::vector<double> n_ism, B, vA, frac;
  for (const auto& p : s.phases) {
    names.push_back(p.name);
    n_ism.push_back(p.number_density);
    B.push_back(p.magnetic_field);
    vA.push_back(p.alfven_speed);
    frac.push_back(p.residence_fraction);
  }
  out.write_strings("phases/name", names, "ISM phase names");
  out.write("phases/number_density", n_ism, "m^-3", "hydrogen number density of each phase");
  out.write("phases/magnetic_field", B, "T", "magnetic field strength of each phase");
  out.write("phases/alfven_speed", vA, "m/s", "Alfven speed of each phase");
  out.write("phases/residence_fraction", frac, "1", "fraction of the time spent in each phase");
  if (!c.history_of_first.empty() && np > 0) {
    std::vector<double> start, end;
    Ints phase;
    for (const auto& seg : c.history_of_first) {
      start.push_back(seg.start);
      end.push_back(seg.end);
      phase.push_back(seg.phase);
    }
    out.write("history/start", start, "s", "segments of the first body's ISM history");
    out.write("history/end", end, "s", "end of each segment, since ejection");
    out.write("history/phase", phase, "1", "index into phases/, -1: averaged medium");
    out.write("history/realised_fraction", realised_fractions(c.history_of_first, np), "1",
        "fraction of the history each phase actually took");
  }
}

// One row per body (docs/artifacts.md, drift.h5 bodies/).
void write_drift_bodies(ArtifactWriter& out, const std::vector<FragmentRow>& bodies,
                        const std::vector<double>& times, const DriftColumns& c) {
  write(out, drift_artifact::time, times);
  write(out, drift_artifact::speed, c.speed);
  write_body_columns(out, bodies);
  out.write("bodies/drift_mass", c.mass, "kg", "pi rho a c^2 (the paper's normalisation)");
  out.write("bodies/initial_speed", c.v0, "m/s", "speed relative to the LSR at ejection");
  write(out, drift_artifact::final_speed, c.vfin);
  out.write("bodies/terminal_speed", c.vterm, "m/s",
            "combined terminal speed of the residence-averaged medium, active effects");
  out.write("bodies/time_to_terminal", c.ttterm, "s",
            "time after which |v/v_term - 1| stays within terminal_tolerance; NaN if never");
  write(out, drift_artifact::terminal_speed_gas_drag, c.vdrag);
  write(out, drift_artifact::terminal_speed_alfven, c.valf);
  out.write_matrix("bodies/terminal_speed_gas_drag_by_phase", c.vdrag_phase, "m/s",
      "closed-form gas-drag terminal speed in each phase, n_bodies x n_phases");
  out.write_matrix("bodies/terminal_speed_alfven_by_phase", c.valf_phase, "m/s",
      "closed-form Alfven-wing terminal speed in each phase, n_bodies x n_phases");
  out.write("bodies/spin_period", c.period, "s", "spin period used for the spin-down times");
  write(out, drift_artifact::harris_damping_time, c.harris);
  out.write("bodies/alfven_spin_down_time", c.spin_down, "s",
            "residence-weighted Alfven-wing spin-down time tau_omega");
  out.write_matrix("bodies/alfven_spin_down_time_by_phase", c.spin_phase, "s",
      "Alfven-wing spin-down time in each phase, n_bodies x n_phases");
}

// The population run (drift.population), when one is asked for.
void write_drift_population(ArtifactWriter& out, const DriftSettings& s, const PopulationResult& pop) {
  out.write("population/c", pop.semi_minor_axis, "m", "shortest semi-axis of each drawn body");
  out.write("population/a", pop.semi_major_axis, "m", "longest semi-axis of each drawn body");
  out.write("population/final_speed", pop.final_speed, "m/s", "speed relative to the LSR at the age");
  out.write("population/terminal_speed", pop.terminal_speed, "m/s",
      "combined terminal speed of the averaged medium");
  out.write("population/bin_edges", pop.bin_edges, "m", "logarithmic bins in c");
  out.write("population/bin_median_speed", pop.bin_median, "m/s", "median final speed in each c bin");
  out.write("population/bin_p16_speed", pop.bin_p16, "m/s",
      "16th percentile of the final speed in each c bin");
  out.write("population/bin_p84_speed", pop.bin_p84, "m/s",
      "84th percentile of the final speed in each c bin");
  out.write("population/bin_count", pop.bin_count, "1", "bodies in each c bin");
  out.write("population/bin_fraction_below_reference", pop.bin_fraction_below_reference, "1",
      "fraction of each bin slower than reference_speed");
  out.write_scalar("population/age", s.population.age, "s", "time integrated since ejection");
  out.write_scalar("population/stellar_dispersion_at_age", pop.stellar_dispersion, "m/s",
      "v_d(age) = v_d0 (age/tau_d0)^(1/2)");
  out.write_scalar("population/reference_speed", s.population.reference_speed, "m/s",
                   "'Oumuamua's speed relative to the LSR");
}

void DriftStage::run(const StageContext& context, ArtifactWriter& out) {
  const DriftSettings& s = settings_;
  GslErrorsAsStatus gsl_guard;
  const auto bodies = bodies_to_run(s, context);
  const auto times = uniform_times(s.age, s.output_points);
  const auto rng = make_rng(seed_, 1u << 20);  // history stream of the body runs
  const DriftColumns columns = drift_bodies(s, bodies, times, rng.get());
  write_drift_settings(out, s, columns);
  write_drift_bodies(out, bodies, times, columns);
  if (s.population.count > 0) write_drift_population(out, s, run_population(s, seed_, context.threads));
  std::ostringstream msg;
  msg << "drift: " << bodies.size() << " bodies, final speed of the first " << columns.vfin.front() / 1e3
      << " km/s (terminal " << columns.vterm.front() / 1e3 << " km/s), " << columns.total_steps << " steps";
  log::info(msg.str());
}

}  // namespace

std::unique_ptr<Stage> make_drift_stage() { return std::make_unique<DriftStage>(); }

}  // namespace tidalfrag::dynamics
