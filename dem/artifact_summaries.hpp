#pragma once
// A few lines of physics from each file the dem stages write, for `tidalfrag info`, the
// run summary and the report (the `summary` of their stage descriptors, core/stage.hpp).
#include <string>

#include "core/artifact.hpp"

namespace tidalfrag::dem {

std::string aggregate_summary(const ArtifactReader& aggregate);
// Headline counts use the fragment rule recorded in dem.h5 (core/fragment_rule.hpp).
std::string dem_summary(const ArtifactReader& dem);
std::string fragments_summary(const ArtifactReader& fragments);  // `tidalfrag fragments` tables
std::string snapshot_summary(const ArtifactReader& snapshot);

}  // namespace tidalfrag::dem
