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
    s.effects = DriftEffects::all().names();
    s.output = {&drift_artifact::schema(), &drift_summary, &drift_headlines};
    s.plot = {"plot_dynamics.py"};  // scripts/plot_dynamics.py ARTIFACT PLOTS_DIR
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
  if (s.body_source == BodySource::dem) {
    const auto it = ctx.inputs.find("dem");
    if (it == ctx.inputs.end())
      ctx.scene_error("drift.body.source", "is 'dem' but no dem artifact is available; run the flyby stage "
                                           "first, give inputs.dem, or set drift.body.source: scene");
    auto rows = read_fragments(it->second, s.fragments);
    if (s.fragment_speed == FragmentSpeed::scene)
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

// One body's row of drift.h5 bodies/ (docs/artifacts.md).
struct DriftBodyRow {
  FragmentRow body;
  double mass = 0.0;               // kg, pi rho a c^2
  double final_speed = 0.0;        // m/s at the age
  double terminal_speed = 0.0;     // m/s, residence-averaged medium, active effects
  double time_to_terminal = 0.0;   // s
  double terminal_speed_gas_drag = 0.0, terminal_speed_alfven = 0.0;  // m/s, closed forms
  double harris_damping_time = 0.0;    // s
  double alfven_spin_down_time = 0.0;  // s, residence-weighted
  std::vector<double> speed;           // m/s at the output times
  std::vector<double> gas_drag_by_phase, alfven_by_phase, spin_down_by_phase;  // per ISM phase
};

// What the drift integration of the bodies gives: a row per body, and the run.
struct DriftRun {
  std::vector<DriftBodyRow> rows;
  std::vector<PhaseSegment> history_of_first;  // the ISM history the first body flew
  long long total_steps = 0;
};

// The closed forms per mechanism and phase, whether or not the effect is switched on in
// the integration: the terminal speeds in the residence-averaged medium and per phase, and
// the Alfven-wing spin-down time per phase and residence-weighted (rates add).
void closed_forms(const DriftSettings& s, const DriftBody& body, DriftBodyRow& row) {
  const DriftEffects all = DriftEffects::all();
  const auto mean = averaged_coefficients(body, s.phases, s.drag_coefficient, all);
  const double g = s.heating.energy_gain_rate();
  row.terminal_speed_gas_drag = combined_terminal_speed({mean.drag, 0.0}, g);
  row.terminal_speed_alfven = combined_terminal_speed({0.0, mean.alfven}, g);
  double spin_rate = 0.0;  // residence-weighted 1/tau_omega
  for (const auto& ph : s.phases) {
    row.gas_drag_by_phase.push_back(ph.number_density > 0
                                        ? gas_drag_terminal_speed(body, ph.number_density, s.drag_coefficient,
                                                                  s.heating)
                                        : std::numeric_limits<double>::infinity());
    row.alfven_by_phase.push_back(ph.magnetic_field > 0
                                      ? alfven_terminal_speed(body, ph.magnetic_field, ph.alfven_speed, s.heating)
                                      : std::numeric_limits<double>::infinity());
    const double tau = alfven_spin_down_time(body, ph.magnetic_field, ph.alfven_speed, s.inclination);
    row.spin_down_by_phase.push_back(tau);
    if (std::isfinite(tau)) spin_rate += ph.residence_fraction / tau;
  }
  row.alfven_spin_down_time = spin_rate > 0 ? 1.0 / spin_rate : std::numeric_limits<double>::infinity();
}

// Integrates every body through its ISM history and evaluates the closed forms per
// mechanism and phase.
DriftRun drift_bodies(const DriftSettings& s, const std::vector<FragmentRow>& bodies,
                      const std::vector<double>& times, gsl_rng* history_rng) {
  const std::size_t nb = bodies.size();
  DriftRun run;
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
    if (i == 0) run.history_of_first = pb.history;
    const auto res = integrate_drift(pb, s.integrator, times, s.terminal_tolerance);
    run.total_steps += res.steps;

    DriftBodyRow row;
    row.body = f;
    row.mass = pb.body.mass();
    row.final_speed = res.final_speed;
    row.terminal_speed = res.reference_terminal_speed;
    row.time_to_terminal = res.time_to_terminal;
    row.speed.assign(res.speed.begin(), res.speed.begin() + static_cast<long>(times.size()));
    closed_forms(s, pb.body, row);
    row.harris_damping_time = f.spin_period > 0 && std::isfinite(f.spin_period)
                                  ? harris_damping_time(f.spin_period, f.a, f.b, f.c, s.damping_constant)
                                  : std::numeric_limits<double>::infinity();
    run.rows.push_back(std::move(row));
    std::ostringstream detail;
    detail << i + 1 << "/" << nb << " bodies, v_final = " << res.final_speed / 1e3 << " km/s";
    progress.update(static_cast<double>(i + 1) / nb, detail.str());
  }
  progress.finish();
  return run;
}

// The root attributes: effects, the ISM history kind, where the bodies came from, the stepper.
void write_run_attributes(ArtifactWriter& out, const DriftSettings& s, const DriftRun& run) {
  namespace d = drift_artifact::attr;
  write_attribute(out, d::effects, s.effects.joined());
  write_attribute(out, d::ism_history, choice_name(s.history));
  write_attribute(out, d::body_source, choice_name(s.body_source));
  write_attribute(out, d::stepper, s.integrator.stepper);
  write_attribute(out, d::integrator_steps, static_cast<std::int64_t>(run.total_steps));
}

// The settings the run used: scalars, ISM phases, the first body's history.
void write_drift_settings(ArtifactWriter& out, const DriftSettings& s, const DriftRun& run) {
  namespace d = drift_artifact;
  write_run_attributes(out, s, run);
  write_scalar(out, d::age, s.age);
  write_scalar(out, d::stellar_dispersion_speed, s.heating.dispersion_speed);
  write_scalar(out, d::heating_time, s.heating.heating_time);
  write_scalar(out, d::stellar_dispersion_at_age, s.heating.dispersion_at(s.age));
  write_scalar(out, d::terminal_tolerance, s.terminal_tolerance);
  static const std::vector<Column<IsmPhase>> phase_columns = {
      {d::phase_name, &IsmPhase::name},
      {d::phase_number_density, &IsmPhase::number_density},
      {d::phase_magnetic_field, &IsmPhase::magnetic_field},
      {d::phase_alfven_speed, &IsmPhase::alfven_speed},
      {d::phase_residence_fraction, &IsmPhase::residence_fraction},
  };
  write_rows(out, s.phases, phase_columns);
  if (run.history_of_first.empty() || s.phases.empty()) return;
  static const std::vector<Column<PhaseSegment>> segment_columns = {
      {d::history_start, &PhaseSegment::start},
      {d::history_end, &PhaseSegment::end},
      {d::history_phase, &PhaseSegment::phase},
  };
  write_rows(out, run.history_of_first, segment_columns);
  write(out, d::history_realised_fraction, realised_fractions(run.history_of_first, s.phases.size()));
}

// One row per body (docs/artifacts.md, drift.h5 bodies/).
void write_drift_bodies(ArtifactWriter& out, const std::vector<FragmentRow>& bodies,
                        const std::vector<double>& times, const DriftRun& run) {
  namespace d = drift_artifact;
  using R = DriftBodyRow;
  static const std::vector<Column<R>> columns = {
      {d::speed, &R::speed},
      {d::drift_mass, &R::mass},
      {d::initial_speed, [](const R& r) { return r.body.v_infinity; }},
      {d::final_speed, &R::final_speed},
      {d::terminal_speed, &R::terminal_speed},
      {d::time_to_terminal, &R::time_to_terminal},
      {d::terminal_speed_gas_drag, &R::terminal_speed_gas_drag},
      {d::terminal_speed_alfven, &R::terminal_speed_alfven},
      {d::terminal_speed_gas_drag_by_phase, &R::gas_drag_by_phase},
      {d::terminal_speed_alfven_by_phase, &R::alfven_by_phase},
      {d::spin_period, [](const R& r) { return r.body.spin_period; }},
      {d::harris_damping_time, &R::harris_damping_time},
      {d::alfven_spin_down_time, &R::alfven_spin_down_time},
      {d::alfven_spin_down_time_by_phase, &R::spin_down_by_phase},
  };
  write(out, d::time, times);
  write_body_columns(out, bodies);
  write_rows(out, run.rows, columns);
}

// The population run (drift.population), when one is asked for: per drawn body, per c bin.
void write_drift_population(ArtifactWriter& out, const DriftSettings& s, const PopulationResult& pop) {
  namespace d = drift_artifact;
  write(out, d::population_c, pop.semi_minor_axis);
  write(out, d::population_a, pop.semi_major_axis);
  write(out, d::population_final_speed, pop.final_speed);
  write(out, d::population_terminal_speed, pop.terminal_speed);
  write(out, d::population_bin_edges, pop.bin_edges);
  write(out, d::population_bin_median_speed, pop.bin_median);
  write(out, d::population_bin_p16_speed, pop.bin_p16);
  write(out, d::population_bin_p84_speed, pop.bin_p84);
  write(out, d::population_bin_count, pop.bin_count);
  write(out, d::population_bin_fraction_below_reference, pop.bin_fraction_below_reference);
  write_scalar(out, d::population_age, s.population.age);
  write_scalar(out, d::population_stellar_dispersion_at_age, pop.stellar_dispersion);
  write_scalar(out, d::population_reference_speed, s.population.reference_speed);
}

void DriftStage::run(const StageContext& context, ArtifactWriter& out) {
  const DriftSettings& s = settings_;
  GslErrorsAsStatus gsl_guard;
  const auto bodies = bodies_to_run(s, context);
  const auto times = uniform_times(s.age, s.output_points);
  const auto rng = make_rng(seed_, 1u << 20);  // history stream of the body runs
  const DriftRun run = drift_bodies(s, bodies, times, rng.get());
  write_drift_settings(out, s, run);
  write_drift_bodies(out, bodies, times, run);
  if (s.population.count > 0) write_drift_population(out, s, run_population(s, seed_, context.threads));
  std::ostringstream msg;
  msg << "drift: " << bodies.size() << " bodies, final speed of the first " << run.rows.front().final_speed / 1e3
      << " km/s (terminal " << run.rows.front().terminal_speed / 1e3 << " km/s), " << run.total_steps << " steps";
  log::info(msg.str());
}

}  // namespace

std::unique_ptr<Stage> make_drift_stage() { return std::make_unique<DriftStage>(); }

}  // namespace tidalfrag::dynamics
