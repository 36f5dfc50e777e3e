#pragma once
// Stage "drift": galactic drift of ISOs to their terminal speed relative to the LSR,
// their spin time scales, and optionally a population (artifact drift.h5).
#include <memory>

#include "core/stage.hpp"

namespace tidalfrag::dynamics {
std::unique_ptr<tidalfrag::Stage> make_drift_stage();
}  // namespace tidalfrag::dynamics

namespace tidalfrag {
using dynamics::make_drift_stage;
}  // namespace tidalfrag
