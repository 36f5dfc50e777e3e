#pragma once
// One line of physics from lightcurve.h5 (the `summary` of the light-curve stage's
// descriptor): the most 'Oumuamua-like body.
#include <string>

#include "core/artifact.hpp"

namespace tidalfrag::lightcurve {

std::string lightcurve_summary(const ArtifactReader& lightcurve);

}  // namespace tidalfrag::lightcurve
