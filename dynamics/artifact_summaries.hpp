#pragma once
// A few lines of physics from drift.h5 and outgassing.h5 (the `summary` of the drift
// and outgassing stages' descriptors).
#include <string>

#include <vector>

#include "core/artifact.hpp"
#include "core/stage.hpp"

namespace tidalfrag::dynamics {

std::string drift_summary(const ArtifactReader& drift);
std::string outgassing_summary(const ArtifactReader& outgassing);

// The sweep table's columns (core/stage.hpp Headline): the slowest and fastest final
// speed and the shortest Harris damping time; how many bodies outgas enough, and the
// smallest rate and inventory margins.
std::vector<Headline> drift_headlines(const ArtifactReader& drift);
std::vector<Headline> outgassing_headlines(const ArtifactReader& outgassing);

}  // namespace tidalfrag::dynamics
