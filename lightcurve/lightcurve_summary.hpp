#pragma once
// One line of physics from lightcurve.h5 (the `summary` of the light-curve stage's
// descriptor): the most 'Oumuamua-like body.
#include <string>

#include <vector>

#include "core/artifact.hpp"
#include "core/stage.hpp"

namespace tidalfrag::lightcurve {

std::string lightcurve_summary(const ArtifactReader& lightcurve);

// The sweep table's columns (core/stage.hpp Headline): the best P(amplitude) and
// P(amplitude and period) over the bodies, and the largest median amplitude.
std::vector<Headline> lightcurve_headlines(const ArtifactReader& lightcurve);

}  // namespace tidalfrag::lightcurve
