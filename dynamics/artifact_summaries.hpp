#pragma once
// A few lines of physics from drift.h5 and outgassing.h5 (the `summary` of the drift
// and outgassing stages' descriptors).
#include <string>

#include "core/artifact.hpp"

namespace tidalfrag::dynamics {

std::string drift_summary(const ArtifactReader& drift);
std::string outgassing_summary(const ArtifactReader& outgassing);

}  // namespace tidalfrag::dynamics
