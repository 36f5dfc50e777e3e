#pragma once
// Jammed rubble piles for the DEM benchmark, prepared the way granular codes prepare
// dense packings: spheres with the paper's size distribution (dN/dr ~ r^-3, r_max/r_min
// = 3, r_min 1.5 m, bulk density 2000 kg/m^3 at the jammed packing) placed at random
// (no overlaps) in a loose sphere; a frictionless, damped compressive collapse under a
// linear central field (a = -g r / R, the interior field of a uniform sphere, a few
// hundred times the pile's own gravity so the collapse takes ~10^4 steps); then friction,
// rolling and twisting on, self-gravity on, the field ramped down to zero and the pile
// relaxed at the flyby's k_N (dem/flyby/relax.hpp). The stiffness used throughout is the
// flyby's (1% overlap at the final pile's escape speed), so no contact is re-sprung
// after jamming and the contact network survives the unloading.
//
// Unloading the field costs contacts: the 1:3 power law has many small grains that
// rattle in the voids once the load is gone, so the released pile's coordination is
// below the confined one's. Both are returned; the confined pile (the collapse's end
// state) carries the contact load of a pile compressed by a few hundred times its
// own gravity.
//
// Prepared piles are cached under out/bench/ (raw binary, one file per N and seed).
#include <cstdint>
#include <filesystem>
#include <string>

#include "dem/engine/particles.hpp"

namespace tidalfrag::bench {

struct DensePileReport {
  double prepare_wall = 0.0;   // s (0 when read from the cache)
  std::uint64_t steps = 0;     // collapse + unload + relax steps
  double packing = 0.0;        // sphere volume / (4/3 pi R^3), R from the second moment
  double coordination = 0.0;           // 2 contacts / N of the released pile
  double confined_coordination = 0.0;  // the same, still held by the collapse field
  bool from_cache = false;
  std::string path;
};

struct DensePile {
  // Under its own gravity alone (field ramped off, relaxed at the flyby's k_N).
  dem::ParticleArrays released;
  // At the end of the frictionless collapse, still held by the field a = -s r
  // (s = confining_strength, 1/s^2), at the same k_N and at rest.
  dem::ParticleArrays confined;
  double confining_strength = 0.0;
};

// Returns the cached piles of `count` spheres, or prepares (and caches) them.
DensePile dense_pile(std::size_t count, std::uint64_t seed, int threads,
                               const std::filesystem::path& cache_dir, DensePileReport* report);

}  // namespace tidalfrag::bench
