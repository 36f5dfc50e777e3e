#pragma once
// Input checks shared by the gravity solvers (internal to dem/engine/gravity).
#include <string>

#include "dem/engine/gravity/gravity.hpp"

namespace tidalfrag::dem::detail {

// Throws std::invalid_argument naming the first bad particle when a pointer is null
// (n > 0), a radius is not > 0, a mass is negative, or a coordinate is not finite.
// `solver` names the caller in the message.
void check_gravity_sources(const GravitySources& s, const std::string& solver);

// Throws std::invalid_argument unless the options are usable by `solver`.
void check_gravity_options(const GravityOptions& options, const std::string& solver);

// Thread count for an OpenMP region: options.threads, or OpenMP's default when 0.
int gravity_threads(const GravityOptions& options);

}  // namespace tidalfrag::dem::detail
