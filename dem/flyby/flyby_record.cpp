#include "dem/flyby/flyby_record.hpp"

#include <algorithm>
#include <cmath>

#include "core/schema.hpp"
#include "dem/flyby/fragments.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

const std::vector<DiagnosticSeries>& diagnostic_series() {
  using S = DiagnosticSample;
  static const std::vector<DiagnosticSeries> table = {
      {"time", "s", "time since periastron", [](const S& s) { return s.engine.time; }},
      {"distance", "m", "star to centre-of-mass distance on the Kepler orbit",
       [](const S& s) { return s.distance; }},
      {"kinetic_energy", "J", "translational kinetic energy in the orbiting frame",
       [](const S& s) { return s.engine.kinetic_energy; }},
      {"rotational_energy", "J", "kinetic energy of the spheres' spins",
       [](const S& s) { return s.engine.rotational_energy; }},
      {"gravitational_energy", "J", "mutual gravitational energy of the spheres",
       [](const S& s) { return s.engine.gravitational_energy; }},
      {"spring_energy", "J", "energy stored in the normal, tangential, rolling and twisting springs",
       [](const S& s) { return s.engine.spring_energy; }},
      {"cohesion_energy", "J", "cohesive bond energy, -c_p (2 beta R_r)^2 x per contact",
       [](const S& s) { return s.engine.cohesion_energy; }},
      {"external_energy", "J", "potential energy in the tidal (and planet) field",
       [](const S& s) { return s.engine.external_energy; }},
      {"total_energy", "J", "sum of the six energies above",
       [](const S& s) { return s.engine.total_energy(); }},
      {"momentum_x", "kg m/s", "total linear momentum, x", [](const S& s) { return s.engine.linear_momentum[0]; }},
      {"momentum_y", "kg m/s", "total linear momentum, y", [](const S& s) { return s.engine.linear_momentum[1]; }},
      {"momentum_z", "kg m/s", "total linear momentum, z", [](const S& s) { return s.engine.linear_momentum[2]; }},
      {"angular_momentum_x", "kg m^2/s", "orbital plus spin angular momentum about the origin, x",
       [](const S& s) { return s.engine.angular_momentum[0]; }},
      {"angular_momentum_y", "kg m^2/s", "orbital plus spin angular momentum about the origin, y",
       [](const S& s) { return s.engine.angular_momentum[1]; }},
      {"angular_momentum_z", "kg m^2/s", "orbital plus spin angular momentum about the origin, z",
       [](const S& s) { return s.engine.angular_momentum[2]; }},
      {"max_overlap_fraction", "1", "largest overlap over the smaller radius of its pair",
       [](const S& s) { return s.engine.max_overlap_fraction; }},
      {"contact_count", "1", "sphere pairs in contact",
       [](const S& s) { return static_cast<double>(s.engine.contact_count); }},
      {"touching_groups", "1", "groups of touching spheres (friends-of-friends at the link fraction)",
       [](const S& s) { return s.touching_groups; }},
  };
  return table;
}

const std::vector<StartQuantity>& start_quantities() {
  using R = StartReport;
  static const std::vector<StartQuantity> table = {
      {"start_coordination", "1", "2 contacts / N at the start of the flyby", [](const R& r) { return r.coordination; }},
      {"start_previous_coordination", "1", "the same one relax window earlier",
       [](const R& r) { return r.previous_coordination; }},
      {"start_stored_coordination", "1", "2 contacts / N of the pile as the aggregate stored it",
       [](const R& r) { return r.stored_coordination; }},
      {"start_max_overlap", "1", "largest overlap over the smaller radius at the start",
       [](const R& r) { return r.max_overlap; }},
      {"start_mean_overlap", "1", "mean overlap over the smaller radius at the start",
       [](const R& r) { return r.mean_overlap; }},
      {"start_kinetic_to_potential", "1", "(K + K_rot)/|U| at the end of the relax, before velocities are zeroed",
       [](const R& r) { return r.kinetic_to_potential; }},
      {"start_contact_histories", "1", "contacts carrying a non-zero tangential spring into the flyby",
       [](const R& r) { return static_cast<double>(r.histories); }},
      {"relax_duration", "s", "time the pile was relaxed at the flyby's contact stiffness",
       [](const R& r) { return r.duration; }},
      {"relax_contact_times", "1", "relax duration over the contact time", [](const R& r) { return r.contact_times; }},
      {"relax_steps", "1", "steps of the relax", [](const R& r) { return static_cast<double>(r.steps); }},
      {"relax_radius_change", "1", "relative change of the second-moment radius during the relax",
       [](const R& r) { return r.radius_change; }},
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
  if (!rec.relax_stop_reason.empty()) w.set_attribute(object, "relax_stop_reason", rec.relax_stop_reason);
}

void write_convergence_state(ArtifactWriter& w, const RunRecord& rec, const std::string& group) {
  const DatasetSpec& spec = dem_artifact::convergence_state;
  if (!rec.convergence.empty())
    write_at(w, group.empty() ? std::string(spec.name) : group + "/" + spec.name, spec, rec.convergence);
}

void read_start_record(const ArtifactReader& r, RunRecord& rec, const std::string& object) {
  rec.start = read_start_values(r, object);
  if (r.has_attribute(object, "relax_stop_reason")) rec.relax_stop_reason = r.attribute(object, "relax_stop_reason");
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
