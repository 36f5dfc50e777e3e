#include "dem/flyby/flyby_record.hpp"

#include <algorithm>
#include <cmath>

#include "core/schema.hpp"
#include "dem/flyby/fragments.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

const std::vector<DiagnosticSeries>& diagnostic_series() {
  using S = DiagnosticSample;
  namespace d = dem_artifact;
  static const std::vector<DiagnosticSeries> table = {
      {d::diagnostics_time, [](const S& s) { return s.engine.time; }},
      {d::diagnostics_distance, [](const S& s) { return s.distance; }},
      {d::diagnostics_kinetic_energy, [](const S& s) { return s.engine.kinetic_energy; }},
      {d::diagnostics_rotational_energy, [](const S& s) { return s.engine.rotational_energy; }},
      {d::diagnostics_gravitational_energy, [](const S& s) { return s.engine.gravitational_energy; }},
      {d::diagnostics_spring_energy, [](const S& s) { return s.engine.spring_energy; }},
      {d::diagnostics_cohesion_energy, [](const S& s) { return s.engine.cohesion_energy; }},
      {d::diagnostics_external_energy, [](const S& s) { return s.engine.external_energy; }},
      {d::diagnostics_total_energy, [](const S& s) { return s.engine.total_energy(); }},
      {d::diagnostics_momentum_x, [](const S& s) { return s.engine.linear_momentum[0]; }},
      {d::diagnostics_momentum_y, [](const S& s) { return s.engine.linear_momentum[1]; }},
      {d::diagnostics_momentum_z, [](const S& s) { return s.engine.linear_momentum[2]; }},
      {d::diagnostics_angular_momentum_x, [](const S& s) { return s.engine.angular_momentum[0]; }},
      {d::diagnostics_angular_momentum_y, [](const S& s) { return s.engine.angular_momentum[1]; }},
      {d::diagnostics_angular_momentum_z, [](const S& s) { return s.engine.angular_momentum[2]; }},
      {d::diagnostics_max_overlap_fraction, [](const S& s) { return s.engine.max_overlap_fraction; }},
      {d::diagnostics_contact_count, [](const S& s) { return static_cast<double>(s.engine.contact_count); }},
      {d::diagnostics_touching_groups, [](const S& s) { return s.touching_groups; }},
  };
  return table;
}

const std::vector<StartQuantity>& start_quantities() {
  using R = StartReport;
  namespace a = dem_artifact::attr;
  static const std::vector<StartQuantity> table = {
      {a::start_coordination, [](const R& r) { return r.coordination; }},
      {a::start_previous_coordination, [](const R& r) { return r.previous_coordination; }},
      {a::start_stored_coordination, [](const R& r) { return r.stored_coordination; }},
      {a::start_max_overlap, [](const R& r) { return r.max_overlap; }},
      {a::start_mean_overlap, [](const R& r) { return r.mean_overlap; }},
      {a::start_kinetic_to_potential, [](const R& r) { return r.kinetic_to_potential; }},
      {a::start_contact_histories, [](const R& r) { return static_cast<double>(r.histories); }},
      {a::relax_duration, [](const R& r) { return r.duration; }},
      {a::relax_contact_times, [](const R& r) { return r.contact_times; }},
      {a::relax_steps, [](const R& r) { return static_cast<double>(r.steps); }},
      {a::relax_radius_change, [](const R& r) { return r.radius_change; }},
  };
  return table;
}

void append_sample(const DiagnosticSample& sample, SeriesColumns& columns) {
  for (const auto& q : diagnostic_series()) columns[q.name].push_back(q.value(sample));
}

void write_series(ArtifactWriter& w, const std::string& group, const SeriesColumns& columns) {
  for (const auto& q : diagnostic_series()) {
    auto it = columns.find(q.name);
    if (it != columns.end()) write_at(w, group + "/" + q.name, DatasetSpec{q.name, q.unit, q.description}, it->second);
  }
}

SeriesColumns read_series(const ArtifactReader& r, const std::string& group) {
  SeriesColumns columns;
  for (const auto& q : diagnostic_series())
    if (r.has(group + "/" + q.name)) columns[q.name] = r.read_doubles(group + "/" + q.name);
  return columns;
}

std::map<std::string, double> start_values(const StartReport& report) {
  std::map<std::string, double> values;
  for (const auto& q : start_quantities()) values[q.name] = q.value(report);
  return values;
}

void write_start_values(ArtifactWriter& w, const std::map<std::string, double>& values, const std::string& object) {
  for (const auto& q : start_quantities()) {
    auto it = values.find(q.name);
    if (it != values.end()) w.set_attribute(object, q.name, it->second, q.unit);
  }
}

std::map<std::string, double> read_start_values(const ArtifactReader& r, const std::string& object) {
  std::map<std::string, double> values;
  for (const auto& q : start_quantities())
    if (r.has_attribute(object, q.name)) values[q.name] = r.attribute_double(object, q.name);
  return values;
}

void write_start_record(ArtifactWriter& w, const RunRecord& rec, const std::string& object) {
  write_start_values(w, rec.start, object);
  if (!rec.relax_stop_reason.empty())
    write_attribute(w, dem_artifact::attr::relax_stop_reason, rec.relax_stop_reason, object);
}

void write_convergence_state(ArtifactWriter& w, const RunRecord& rec, const std::string& group) {
  const DatasetSpec& spec = dem_artifact::convergence_state;
  if (!rec.convergence.empty())
    write_at(w, group.empty() ? std::string(spec.name) : group + "/" + spec.name, spec, rec.convergence);
}

void read_start_record(const ArtifactReader& r, RunRecord& rec, const std::string& object) {
  rec.start = read_start_values(r, object);
  const char* stop = dem_artifact::attr::relax_stop_reason.name;
  if (r.has_attribute(object, stop)) rec.relax_stop_reason = r.attribute(object, stop);
}

void record_diagnostics(Simulation& sim, const KeplerOrbit& orbit, double link_fraction,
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

}  // namespace tidalfrag::dem
