#pragma once
// The dynamics stages' random streams; the GSL handles and the error-handler switch are
// core's (core/gsl_handles.hpp).
#include "core/gsl_handles.hpp"

namespace tidalfrag::dynamics {

// A reproducible generator (mt19937) seeded from the scene; `stream` separates
// independent draws (one per ISO) so results do not depend on the thread count.
GslRng make_rng(unsigned long seed, unsigned long stream = 0);

}  // namespace tidalfrag::dynamics
