#pragma once
// The `aggregate` stage: builds and settles the parent rubble pile and writes
// aggregate.h5 (docs/artifacts.md), which flyby scenes start from.
#include <memory>

#include "core/stage.hpp"

namespace tidalfrag::dem {
std::unique_ptr<tidalfrag::Stage> make_aggregate_stage();
}  // namespace tidalfrag::dem
