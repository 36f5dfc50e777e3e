#pragma once
// Stage "lightcurve": would the flyby's fragments look like 'Oumuamua? Light curves of
// dem.h5 fragments (optional input) and of idealised ellipsoids for many random
// angular-momentum directions, their amplitudes and dominant periods, and the fraction
// that matches the observed light curve (artifact lightcurve.h5, docs/scene_lightcurve.md).
#include <memory>

#include "core/stage.hpp"

namespace tidalfrag::lightcurve {
std::unique_ptr<tidalfrag::Stage> make_lightcurve_stage();
}  // namespace tidalfrag::lightcurve

namespace tidalfrag {
using lightcurve::make_lightcurve_stage;
}  // namespace tidalfrag
