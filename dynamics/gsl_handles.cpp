#include "dynamics/gsl_handles.hpp"

#include <stdexcept>

namespace tidalfrag::dynamics {

GslRng make_rng(unsigned long seed, unsigned long stream) {
  GslRng rng(gsl_rng_alloc(gsl_rng_mt19937));
  if (!rng) throw std::runtime_error("make_rng: gsl_rng_alloc failed (out of memory)");
  // SplitMix64-style mixing so neighbouring (seed, stream) pairs give unrelated states.
  unsigned long long z = static_cast<unsigned long long>(seed) * 0x9E3779B97F4A7C15ULL +
                         static_cast<unsigned long long>(stream) + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  gsl_rng_set(rng.get(), static_cast<unsigned long>(z & 0xFFFFFFFFULL) | 1UL);
  return rng;
}

}  // namespace tidalfrag::dynamics
