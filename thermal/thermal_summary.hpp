#pragma once
// A few lines of physics from thermal.h5 (the `summary` of the thermal stage's
// descriptor): peak surface temperature and front depths per run.
#include <string>

#include "core/artifact.hpp"

namespace tidalfrag::thermal {

std::string thermal_summary(const ArtifactReader& thermal);

}  // namespace tidalfrag::thermal
