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

namespace attr {
inline const AttributeSpec size_index{"size_index", "1", "power-law index of the sphere radii"};
inline const AttributeSpec size_distribution{
    "size_distribution", "", "differential (dN/dr ~ r^size_index) or cumulative (N(>r) ~ r^size_index)"};
inline const AttributeSpec bulk_density{"bulk_density", "kg/m^3", "bulk density of the pile", ValueRule::positive};
inline const AttributeSpec body_radius{"body_radius", "m", "radius of the pile", ValueRule::positive};
inline const AttributeSpec particle_density{"particle_density", "kg/m^3", "density of the spheres' material",
                                            ValueRule::positive};
inline const AttributeSpec max_overlap_fraction{"max_overlap_fraction", "1",
                                                "largest overlap over the smaller radius of its pair"};
inline const AttributeSpec settle_time{"settle_time", "s", "time the builder ran (collapse and rest)"};
inline const AttributeSpec settle_steps{"settle_steps", "1", "steps the builder ran (collapse and rest)"};
inline const AttributeSpec settled{"settled", "1", "1: K/|U| fell below the rest criterion within the time limit"};
}  // namespace attr

// Every dataset and root attribute, in write order (docs/artifacts.md).
inline const std::vector<DatasetSpec>& datasets() {
  static const std::vector<DatasetSpec> list = {position, velocity, spin, radius, mass};
  return list;
}
inline const std::vector<AttributeSpec>& attributes() {
  using namespace attr;
  static const std::vector<AttributeSpec> list = {size_index,  size_distribution, bulk_density,
                                                  body_radius, particle_density,  max_overlap_fraction,
                                                  settle_time, settle_steps,      settled};
  return list;
}

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.aggregate",
                                1,
                                {position, velocity, spin, radius, mass},
                                {position, velocity, spin, radius, mass},
                                {attr::body_radius, attr::bulk_density, attr::particle_density}};
  return s;
}

}  // namespace tidalfrag::aggregate_artifact
