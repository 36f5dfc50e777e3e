#include "thermal/thermal_stage.hpp"

#include <omp.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/number_format.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/log.hpp"
#include "dem/schema/dem_artifact.hpp"
#include "thermal/flux_history.hpp"
#include "thermal/thermal_output.hpp"
#include "thermal/thermal_run.hpp"
#include "thermal/thermal_settings.hpp"
#include "thermal/schema/thermal_artifact.hpp"
#include "thermal/thermal_summary.hpp"

namespace tidalfrag {
namespace {

using namespace tidalfrag::thermal;

struct Job {
  std::string group;
  long long fragment_index = -1;
  double gravitational_parameter = 0.0, periastron_distance = 0.0, eccentricity = 1.0;
  double flux_1AU = 0.0;
  double start_time = 0.0, end_time = 0.0, initial_temperature = 10.0;
  std::optional<std::pair<double, double>> observation_span;
  // Effect ice_retreat: the job whose final ice tables start this one (the Solar System
  // passage continues formation/run_000: the Gyr drift at ~10 K moves no table).
  std::optional<std::size_t> tables_from;
  std::vector<double> initial_table_depths;  // filled before the run
};

std::string run_name(std::size_t i) {
  char b[32];
  std::snprintf(b, sizeof b, "run_%03zu", i);
  return b;
}

// Per fragment of dem.h5: is its surface the parent's original surface (exposed before
// the flyby began) rather than one the flyby opened? dem.h5 says so in
// fragments/parent_surface (docs/artifacts.md); files without that column are judged by
// exposure_time <= the flyby's start_time attribute, and without either, not at all.
std::vector<char> parent_surface(const ArtifactReader& dem, const dem_artifact::FragmentTable& t) {
  std::vector<char> parent(t.rows(), 0);
  if (!t.parent_surface.empty()) {
    for (std::size_t i = 0; i < t.rows(); ++i) parent[i] = t.parent_surface[i] != 0;
  } else if (dem.has_attribute("/", dem_artifact::attr::start_time.name)) {
    const double flyby_start = dem.attribute_double("/", dem_artifact::attr::start_time.name);
    for (std::size_t i = 0; i < t.rows(); ++i) parent[i] = t.exposure_time[i] <= flyby_start;
  }
  return parent;
}

// The stage in one constant (core/stage.hpp): what the pipeline plans, caches, verifies
// and summarises it by.
const StageDescriptor& thermal_descriptor() {
  static const StageDescriptor descriptor = [] {
    StageDescriptor s;
    s.name = "thermal";
    s.description = "1-D heat conduction (CVODE) and sublimation fronts along the host-star and Solar System passages";
    s.artifact = "thermal";
    s.optional_inputs = {"dem"};
    s.sections = {"thermal"};
    s.effects = ThermalEffects::all().names();
    s.output = {&thermal_artifact::schema(), &thermal_summary, &thermal_headlines};
    s.plot = {"plot_thermal.py"};  // scripts/plot_thermal.py ARTIFACT PLOTS_DIR
    return s;
  }();
  return descriptor;
}

class ThermalStage final : public Stage {
 public:
  const StageDescriptor& descriptor() const override { return thermal_descriptor(); }

  void configure(ConfigNode& root, const SceneHeader& scene) override {
    settings_ = read_thermal_settings(root.child("thermal"), scene);
  }

  void run(const StageContext& context, ArtifactWriter& out) override {
    if (!settings_) throw std::logic_error("thermal stage: run() before configure()");
    const ThermalSettings& s = *settings_;
    std::vector<Job> jobs = make_jobs(context, s);
    std::vector<RunResult> results(jobs.size());
    std::vector<std::exception_ptr> errors(jobs.size());
    const int threads = std::max(1, std::min<int>(context.threads > 0 ? context.threads : omp_get_max_threads(),
                                                  static_cast<int>(jobs.size())));
    // Two waves: the jobs that start from their scene's tables, then those that continue
    // another job's (the passage after formation/run_000).
    for (const bool continued : {false, true}) {
      if (continued)
        for (Job& job : jobs)
          if (job.tables_from && !errors[*job.tables_from]) job.initial_table_depths = results[*job.tables_from].final_table_depth;
#pragma omp parallel for schedule(dynamic) num_threads(threads)
      for (long j = 0; j < static_cast<long>(jobs.size()); ++j) {
        if (jobs[j].tables_from.has_value() != continued) continue;
        try {
          results[j] = run_job(jobs[j], s);
        } catch (...) {
          errors[j] = std::current_exception();
        }
      }
    }
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (!errors[j]) continue;
      try {
        std::rethrow_exception(errors[j]);
      } catch (const std::exception& e) {
        throw std::runtime_error("thermal stage, " + jobs[j].group + ": " + e.what());
      }
    }
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      RunDescription d;
      d.group = jobs[j].group;
      d.fragment_index = jobs[j].fragment_index;
      d.start_time = jobs[j].start_time;
      d.end_time = jobs[j].end_time;
      d.initial_temperature = jobs[j].initial_temperature;
      d.depths = s.output.depths;
      d.species = s.species;
      d.grid = &s.grid;
      d.passage = jobs[j].observation_span.has_value();
      if (s.column.ice_retreat) {
        d.ice = &*s.column.ice_retreat;
        d.initial_table_depths = jobs[j].initial_table_depths;
        if (d.initial_table_depths.empty())
          for (const auto& sp : d.ice->species) d.initial_table_depths.push_back(sp.initial_depth);
      }
      if (d.passage) d.observation_span = *jobs[j].observation_span;
      write_run(out, d, results[j]);
      log::info("thermal " + d.group + ": peak surface " +
                readable_number(results[j].peak_surface_temperature) + " K, " +
                std::to_string(results[j].statistics.steps) + " steps");
    }
    namespace ta = thermal_artifact::attr;
    write_attribute(out, ta::albedo, s.material.albedo);
    write_attribute(out, ta::emissivity, s.material.emissivity);
    write_attribute(out, ta::conductivity, s.material.conductivity);
    write_attribute(out, ta::density, s.material.density);
    write_attribute(out, ta::heat_capacity, s.material.heat_capacity);
    write_attribute(out, ta::illumination, s.column.illumination.factor);
    // Time-mean mu of the column: mu0, or mu0/pi for the spinning equatorial element
    // (mean of max(0, cos)); the outgassing check matches its inventory area to it.
    const Illumination& il = s.column.illumination;
    write_attribute(out, ta::mean_illumination, il.spinning() ? il.factor / constants::pi : il.factor);
    write_attribute(out, ta::column_depth, s.grid.depth());
  }

 private:
  static std::vector<Job> make_jobs(const StageContext& context, const ThermalSettings& s) {
    std::vector<Job> jobs;
    if (s.formation) {
      const PassageSettings& f = *s.formation;
      const double mu = constants::G * f.star.mass;
      auto start_for = [&](double exposure_time) {
        if (f.exposure == Exposure::periastron) return 0.0;
        if (f.exposure == Exposure::fragment) return std::max(f.start_time, exposure_time);
        return f.start_time;
      };
      if (f.source == PassageSource::scene) {
        Job j;
        j.group = std::string(thermal_artifact::kFormation) + "/" + run_name(0);
        j.gravitational_parameter = mu;
        j.periastron_distance = f.orbit.periastron_distance;
        j.eccentricity = f.orbit.eccentricity;
        j.flux_1AU = f.star.flux_1AU;
        j.start_time = start_for(f.start_time);
        j.end_time = f.end_time;
        j.initial_temperature = f.initial_temperature;
        jobs.push_back(j);
      } else {
        auto it = context.inputs.find("dem");
        if (it == context.inputs.end())
          context.scene_error("thermal.formation.source",
                              "is 'fragments' but no dem.h5 artifact is available; add the flyby stage to "
                              "the scene, give inputs.dem, or use 'source: scene'");
        const ArtifactSchema& schema = dem_artifact::schema();
        ArtifactReader dem(it->second, schema.name, schema.version);
        const dem_artifact::FragmentTable table = dem_artifact::read_fragment_table(dem, dem_artifact::orbit_columns);
        const std::vector<char> parent = parent_surface(dem, table);
        for (const std::size_t i : dem_artifact::select_rows(table, f.fragments)) {
          Job j;
          j.group = std::string(thermal_artifact::kFormation) + "/" + run_name(jobs.size());
          j.fragment_index = static_cast<long long>(i);
          j.gravitational_parameter = mu;
          j.periastron_distance = table.periastron_distance[i];
          j.eccentricity = table.eccentricity[i];
          j.flux_1AU = f.star.flux_1AU;
          // The parent's original surface has been exposed since formation.start_time.
          j.start_time = f.exposure == Exposure::fragment && parent[i] ? f.start_time : start_for(table.exposure_time[i]);
          j.end_time = f.end_time;
          j.initial_temperature = f.initial_temperature;
          if (!(j.end_time > j.start_time))
            context.scene_error("thermal.formation.end_time",
                                "fragment " + std::to_string(i) + " of dem.h5 is exposed after it; raise end_time");
          jobs.push_back(j);
        }
        if (jobs.empty())
          log::warn("thermal stage: no fragment of dem.h5 passes thermal.formation.fragments");
      }
    }
    if (s.passage) {
      const PassageSettings& p = *s.passage;
      Job j;
      j.group = std::string(thermal_artifact::kPassage) + "/" + run_name(0);
      j.gravitational_parameter = constants::G * p.star.mass;
      j.periastron_distance = p.orbit.periastron_distance;
      j.eccentricity = p.orbit.eccentricity;
      j.flux_1AU = p.star.flux_1AU;
      j.start_time = p.start_time;
      j.end_time = p.end_time;
      j.initial_temperature = p.initial_temperature;
      j.observation_span = p.observation_span ? p.observation_span
                                              : std::make_optional(std::make_pair(p.end_time, p.end_time));
      if (s.column.ice_retreat && !jobs.empty()) j.tables_from = 0;  // formation/run_000
      jobs.push_back(j);
    }
    return jobs;
  }

  static RunResult run_job(const Job& job, const ThermalSettings& s) {
    const KeplerOrbit orbit(job.gravitational_parameter, job.periastron_distance, job.eccentricity);
    const StellarOrbitFlux flux(orbit, job.flux_1AU);
    const HeatColumn column(s.grid, s.material, flux, s.column);
    RunSpec spec;
    spec.start_time = job.start_time;
    spec.end_time = job.end_time;
    spec.initial_temperature = job.initial_temperature;
    spec.output_times = sample_times(job.start_time, job.end_time, s.output.samples, s.output.spacing,
                                     s.output.time_scale);
    for (double t : s.output.profile_times)
      if (t >= job.start_time && t <= job.end_time) spec.profile_times.push_back(t);
    spec.probe_depths = s.output.depths;
    spec.species = s.species;
    spec.breakpoints = {0.0};  // periastron: never step over the flux spike
    spec.observation_span = job.observation_span;
    spec.rtol = s.rtol;
    spec.atol = s.atol;
    spec.max_steps = s.max_steps;
    spec.initial_table_depths = job.initial_table_depths;
    return run_thermal(column, spec);
  }

  std::optional<ThermalSettings> settings_;
};

}  // namespace

}  // namespace tidalfrag

namespace tidalfrag::thermal {
std::unique_ptr<Stage> make_thermal_stage() { return std::make_unique<ThermalStage>(); }
}  // namespace tidalfrag::thermal
