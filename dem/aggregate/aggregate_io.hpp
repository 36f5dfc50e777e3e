#pragma once
// The aggregate artifact (aggregate.h5, schema tidalfrag.aggregate v1): a settled
// rubble pile at rest, read by the flyby stage, the DEM benchmark and tests.
#include <filesystem>
#include <string>

#include "core/artifact.hpp"
#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

struct StoredAggregate {
  ParticleArrays particles;   // centre of mass at the origin, at rest; uniform-sphere inertia
  double body_radius = 0.0;   // m (attribute, or the outer extent when absent)
  double bulk_density = 0.0;  // kg/m^3
  std::string hash;           // artifact_hash attribute (cache provenance), may be empty
};

// The particle datasets of dem.h5 and its snapshots, laid out as in aggregate.h5 but in
// the flyby's frame: particles/position, velocity, spin (N x 3), radius and mass (N),
// through their specs in dem/schema/dem_artifact.hpp (state_position, ...).
void write_particles(ArtifactWriter& w, const ParticleArrays& p);

// The particle datasets under `group` of any artifact that holds them (aggregate.h5,
// dem.h5, snapshots, checkpoints), as stored (no shift), with uniform-sphere inertia.
// Throws ArtifactError naming the file for missing or inconsistent datasets.
ParticleArrays read_particle_state(const ArtifactReader& r, const std::string& group);

// Throws ArtifactError naming the file for a wrong schema or inconsistent datasets.
StoredAggregate read_aggregate(const std::filesystem::path& path);

}  // namespace tidalfrag::dem
