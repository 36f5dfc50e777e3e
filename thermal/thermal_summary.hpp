#pragma once
// A few lines of physics from thermal.h5 (the `summary` of the thermal stage's
// descriptor): peak surface temperature and front depths per run.
#include <string>

#include <vector>

#include "core/artifact.hpp"
#include "core/stage.hpp"

namespace tidalfrag::thermal {

std::string thermal_summary(const ArtifactReader& thermal);

// The sweep table's columns (core/stage.hpp Headline), per phase (formation, passage):
// the hottest peak surface temperature and each species' deepest front over its runs.
std::vector<Headline> thermal_headlines(const ArtifactReader& thermal);

}  // namespace tidalfrag::thermal
