#include "dem/aggregate_io.hpp"

#include <algorithm>
#include <cmath>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "dem/schema/aggregate_artifact.hpp"

namespace tidalfrag::dem {

namespace fs = std::filesystem;

ParticleArrays read_particle_state(const ArtifactReader& r, const std::string& group) {
  const std::string where = r.path().string() + ": " + group + "/";
  ParticleArrays p;
  unstack_columns(r.read_matrix(group + "/position"), p.x, p.y, p.z, where + "position");
  unstack_columns(r.read_matrix(group + "/velocity"), p.vx, p.vy, p.vz, where + "velocity");
  unstack_columns(r.read_matrix(group + "/spin"), p.wx, p.wy, p.wz, where + "spin");
  p.radius = r.read_doubles(group + "/radius");
  p.mass = r.read_doubles(group + "/mass");
  if (p.radius.size() != p.size() || p.mass.size() != p.size())
    throw ArtifactError(where + "radius and " + group + "/mass must have one entry per row of " + group +
                        "/position (" + std::to_string(p.size()) + ")");
  if (p.size() == 0) throw ArtifactError(r.path().string() + ": no particles under " + group + "/");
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
  a.body_radius = r.has_attribute("/", "body_radius") ? r.attribute_double("/", "body_radius") : extent;
  a.bulk_density = r.has_attribute("/", "bulk_density")
                       ? r.attribute_double("/", "bulk_density")
                       : p.total_mass() / (4.0 / 3.0 * constants::pi * std::pow(a.body_radius, 3));
  // Label and bytes: the flyby's checkpoint key must change when the file's content does.
  a.hash = (r.has_attribute("/", "artifact_hash") ? r.artifact_hash() : std::string()) + "@" + r.content_id();
  return a;
}

void write_particles(ArtifactWriter& w, const std::string& group, const ParticleArrays& p) {
  w.write_matrix(group + "/position", stack_columns(p.x, p.y, p.z), "m",
                 "position relative to the reference centre of mass (N x 3)");
  w.write_matrix(group + "/velocity", stack_columns(p.vx, p.vy, p.vz), "m/s",
                 "velocity relative to the reference orbit (N x 3)");
  w.write_matrix(group + "/spin", stack_columns(p.wx, p.wy, p.wz), "rad/s", "angular velocity (N x 3)");
  w.write(group + "/radius", p.radius, "m", "sphere radius");
  w.write(group + "/mass", p.mass, "kg", "sphere mass");
}

}  // namespace tidalfrag::dem
