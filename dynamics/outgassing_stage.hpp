#pragma once
// Stage "outgassing": can sublimating H2O drive 'Oumuamua's non-gravitational
// acceleration, for the nominal body or each dem fragment (artifact outgassing.h5).
// Optional inputs: thermal (front depths), dem (fragment shapes).
#include <memory>

#include "core/stage.hpp"

namespace tidalfrag::dynamics {
std::unique_ptr<tidalfrag::Stage> make_outgassing_stage();
}  // namespace tidalfrag::dynamics

namespace tidalfrag {
using dynamics::make_outgassing_stage;
}  // namespace tidalfrag
