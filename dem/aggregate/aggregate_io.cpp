#include "dem/aggregate/aggregate_io.hpp"

#include <algorithm>
#include <cmath>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "dem/schema/aggregate_artifact.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

namespace fs = std::filesystem;

namespace {

// One column of the particle state: rank 1 (a scalar is not a column) with one entry
// per row of position, every value allowed by `positive` (> 0) or finite. A crafted
// file with a short, empty or scalar column would otherwise be indexed past its end.
void check_column(const ArtifactReader& r, const std::string& name, const std::vector<double>& values,
                  std::size_t rows, bool positive) {
  const std::string where = r.path().string() + ": dataset '" + name + "'";
  if (r.shape(name).size() != 1 && r.shape(name).size() != 2)
    throw ArtifactError(where + " has rank " + std::to_string(r.shape(name).size()) + "; expected one value a particle");
  if (values.size() != rows)
    throw ArtifactError(where + " has " + std::to_string(values.size()) + " values, expected " + std::to_string(rows) +
                        " (one per row of the position table; the file is damaged or was not written by tidalfrag)");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]) || (positive && !(values[i] > 0.0)))
      throw ArtifactError(where + ": element " + std::to_string(i) + " is " + std::to_string(values[i]) +
                          "; allowed: " + (positive ? "finite and > 0" : "finite"));
}

}  // namespace

ParticleArrays read_particle_state(const ArtifactReader& r, const std::string& group) {
  const std::string where = r.path().string() + ": " + group + "/";
  ParticleArrays p;
  unstack_columns(r.read_matrix(group + "/position"), p.x, p.y, p.z, where + "position");
  if (p.size() == 0) throw ArtifactError(r.path().string() + ": no particles under " + group + "/");
  const std::size_t rows = p.size();
  for (const auto* c : {&p.x, &p.y, &p.z}) check_column(r, group + "/position", *c, rows, false);
  unstack_columns(r.read_matrix(group + "/velocity"), p.vx, p.vy, p.vz, where + "velocity");
  for (const auto* c : {&p.vx, &p.vy, &p.vz}) check_column(r, group + "/velocity", *c, rows, false);
  unstack_columns(r.read_matrix(group + "/spin"), p.wx, p.wy, p.wz, where + "spin");
  for (const auto* c : {&p.wx, &p.wy, &p.wz}) check_column(r, group + "/spin", *c, rows, false);
  p.radius = r.read_doubles(group + "/radius");
  check_column(r, group + "/radius", p.radius, rows, true);
  p.mass = r.read_doubles(group + "/mass");
  check_column(r, group + "/mass", p.mass, rows, true);
  p.inertia.assign(p.size(), 0.0);
  p.set_uniform_sphere_inertia();
  return p;
}

StoredAggregate read_aggregate(const fs::path& path) {
  const ArtifactSchema& schema = aggregate_artifact::schema();
  ArtifactReader r(path, schema.name, schema.version);
  StoredAggregate a;
  a.particles = read_particle_state(r, "particles");
  ParticleArrays& p = a.particles;
  // Offsets from the reference centre of mass, which carries the whole orbital motion.
  double c[3], v[3];
  p.centre_of_mass(c);
  p.centre_of_mass_velocity(v);
  p.shift(c, v);
  double extent = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    extent = std::max(extent, std::hypot(p.x[i], p.y[i], p.z[i]) + p.radius[i]);
  a.body_radius = r.has_attribute("/", aggregate_artifact::attr::body_radius.name)
                      ? r.attribute_double("/", aggregate_artifact::attr::body_radius.name)
                      : extent;
  a.bulk_density = r.has_attribute("/", aggregate_artifact::attr::bulk_density.name)
                       ? r.attribute_double("/", aggregate_artifact::attr::bulk_density.name)
                       : p.total_mass() / (4.0 / 3.0 * constants::pi * std::pow(a.body_radius, 3));
  // Label and bytes: the flyby's checkpoint key must change when the file's content does.
  a.hash = (r.has_attribute("/", "artifact_hash") ? r.artifact_hash() : std::string()) + "@" + r.content_id();
  return a;
}

void write_particles(ArtifactWriter& w, const ParticleArrays& p) {
  namespace d = dem_artifact;
  write(w, d::state_position, stack_columns(p.x, p.y, p.z));
  write(w, d::state_velocity, stack_columns(p.vx, p.vy, p.vz));
  write(w, d::state_spin, stack_columns(p.wx, p.wy, p.wz));
  write(w, d::particle_radius, p.radius);
  write(w, d::particle_mass, p.mass);
}

}  // namespace tidalfrag::dem
