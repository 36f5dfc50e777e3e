#pragma once
// What the flyby records while it runs, each quantity named once with its unit and
// description (docs/artifacts.md, dem.h5 `diagnostics/*` and the `start_*`/`relax_*`
// root attributes): the diagnostics time series, the settled start and the surface
// exposure times, gathered in a RunRecord. The same tables write dem.h5, write the
// checkpoint state and read it back.
#include <map>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/kepler.hpp"
#include "dem/flyby/relax.hpp"
#include "dem/engine/simulation.hpp"

namespace tidalfrag::dem {

// One diagnostics sample: the engine's diagnostics plus what the stage adds.
struct DiagnosticSample {
  const Diagnostics& engine;
  double distance;         // star-to-centre-of-mass distance on the Kepler orbit, m
  double touching_groups;  // friends-of-friends groups at the fragment rule's link fraction
};

// One recorded quantity: a column of dem.h5 `diagnostics/` or a root attribute, named
// by its spec in dem/schema/dem_artifact.hpp and paired here with where its value comes from.
template <class Source>
struct RecordedQuantity {
  template <class Spec>
  RecordedQuantity(const Spec& spec, double (*get)(const Source&))
      : name(spec.name), unit(spec.units), description(spec.description), value(get) {}
  const char* name;
  const char* unit;
  const char* description;
  double (*value)(const Source&);
};

using DiagnosticSeries = RecordedQuantity<DiagnosticSample>;
using StartQuantity = RecordedQuantity<StartReport>;

// The diagnostics series, in the order dem.h5 lists them.
const std::vector<DiagnosticSeries>& diagnostic_series();
// The settled start's quantities (root attributes of dem.h5).
const std::vector<StartQuantity>& start_quantities();

using SeriesColumns = std::map<std::string, std::vector<double>>;

// Appends one sample to every column.
void append_sample(const DiagnosticSample& sample, SeriesColumns& columns);
// Writes the columns under `group`/ with units and descriptions; reads back those present.
void write_series(ArtifactWriter& w, const std::string& group, const SeriesColumns& columns);
SeriesColumns read_series(const ArtifactReader& r, const std::string& group);

// The settled start as name -> value, and as root attributes with units.
std::map<std::string, double> start_values(const StartReport& report);
void write_start_values(ArtifactWriter& w, const std::map<std::string, double>& values,
                        const std::string& object = "/");
std::map<std::string, double> read_start_values(const ArtifactReader& r, const std::string& object = "/");

// Everything the flyby accumulates besides the simulation itself; kept in the
// checkpoint state (dem/flyby/flyby_checkpoint.hpp) so that a resume is exact.
struct RunRecord {
  std::vector<double> exposure;  // per particle: first time on a surface (NaN: not yet)
  double next_exposure = 0.0;    // s since periastron of the next exposure sample
  double next_diagnostic = 0.0;  // s since periastron of the next diagnostics sample
  SeriesColumns series;          // diagnostics time series
  std::map<std::string, double> start;  // the settled start (start_values), kept for dem.h5
  std::string relax_stop_reason;        // "levelled", "cap", or empty without a relax
  std::vector<double> convergence;      // ConvergenceTracker::state() (end_time: converged)
  // Wall time (s) and count of the segments before this one: an interrupted run that
  // resumes from its checkpoint carries them on, so dem.h5 reports the whole run's cost.
  double earlier_wall_time = 0.0;
  std::int64_t earlier_segments = 0;
  // The builds (version+commit) that ran the run so far, in order, each named once
  // per stretch of segments it ran; more than one only after a resume across builds.
  std::vector<std::string> builds;
};

// The settled start and the convergence state as root attributes / a dataset.
void write_start_record(ArtifactWriter& w, const RunRecord& rec, const std::string& object = "/");
void read_start_record(const ArtifactReader& r, RunRecord& rec, const std::string& object = "/");
void write_convergence_state(ArtifactWriter& w, const RunRecord& rec, const std::string& group = "");

// Appends one diagnostics sample of `sim` (touching groups at `link_fraction`).
void record_diagnostics(Simulation& sim, const KeplerOrbit& orbit, double link_fraction, RunRecord& rec);

// Marks the particles on a surface of their touching group (`labels`) that have no
// exposure time yet with time t.
void sample_exposure(const ParticleArrays& p, const std::vector<std::int64_t>& labels, double t,
                     std::vector<double>& exposure);

}  // namespace tidalfrag::dem
