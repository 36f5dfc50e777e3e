#include "dem/aggregate_io.hpp"

#include <algorithm>
#include <cmath>

#include "core/artifact.hpp"
#include "core/constants.hpp"

namespace tidalfrag::dem {

namespace fs = std::filesystem;

StoredAggregate read_aggregate(const fs::path& path) {
  ArtifactReader r(path, "tidalfrag.aggregate", 1);
  StoredAggregate a;
  ParticleArrays& p = a.particles;
  unstack_columns(r.read_matrix("particles/position"), p.x, p.y, p.z, path.string() + ": particles/position");
  unstack_columns(r.read_matrix("particles/velocity"), p.vx, p.vy, p.vz, path.string() + ": particles/velocity");
  unstack_columns(r.read_matrix("particles/spin"), p.wx, p.wy, p.wz, path.string() + ": particles/spin");
  p.radius = r.read_doubles("particles/radius");
  p.mass = r.read_doubles("particles/mass");
  if (p.radius.size() != p.size() || p.mass.size() != p.size())
    throw ArtifactError(path.string() + ": particles/radius and particles/mass must have one entry "
                        "per row of particles/position (" + std::to_string(p.size()) + ")");
  if (p.size() == 0) throw ArtifactError(path.string() + ": the aggregate has no particles");
  p.inertia.assign(p.size(), 0.0);
  p.set_uniform_sphere_inertia();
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
