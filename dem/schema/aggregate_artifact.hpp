#pragma once
// The contract of aggregate.h5 (schema tidalfrag.aggregate), written by the aggregate
// stage (dem/aggregate/aggregate_stage.cpp) and read by the flyby and the pipeline
// (docs/artifacts.md). Header-only, core only (core/schema.hpp).
#include "core/schema.hpp"

namespace tidalfrag::aggregate_artifact {

inline const DatasetSpec position{"particles/position", "m", "sphere centres, centre of mass at the origin",
                                  ValueRule::finite};
inline const DatasetSpec velocity{"particles/velocity", "m/s", "zero: the pile is at rest", ValueRule::finite};
inline const DatasetSpec spin{"particles/spin", "rad/s", "zero: the pile is at rest", ValueRule::finite};
// The name, unit and rule readers hold the radii to; the file's description names the
// size law (the two specs below).
inline const DatasetSpec radius{"particles/radius", "m", "sphere radii", ValueRule::positive};
// What the writer writes, by the size law (aggregate.size_distribution).
inline const DatasetSpec radius_cumulative{"particles/radius", "m", "sphere radii, N(>r) ~ r^size_index",
                                           ValueRule::positive};
inline const DatasetSpec radius_differential{"particles/radius", "m", "sphere radii, dN/dr ~ r^size_index",
                                             ValueRule::positive};
inline const DatasetSpec mass{"particles/mass", "kg", "sphere masses at particle_density", ValueRule::positive};

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.aggregate",
                                1,
                                {position, velocity, spin, radius, mass},
                                {position, velocity, spin, radius, mass},
                                {{"body_radius", "m", ValueRule::positive},
                                 {"bulk_density", "kg/m^3", ValueRule::positive},
                                 {"particle_density", "kg/m^3", ValueRule::positive}}};
  return s;
}

}  // namespace tidalfrag::aggregate_artifact
