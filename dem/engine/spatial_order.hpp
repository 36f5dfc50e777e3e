#pragma once
// Space-filling-curve order of the particles (internal to the DEM engine).
//
// The engine keeps its particles in "slots" sorted along a Morton (Z-order) curve of
// their positions and re-sorts them at neighbour-list rebuilds, so the two particles
// of a contact pair and the pairs of one particle sit close together in memory (a
// jammed pile read in random order costs ~3x more per contact, docs/performance.md).
// ids[slot] is the caller's index of the particle held in `slot`; everything the
// engine shows (particles(), contact pairs, checkpoints) is in the caller's order.
#include <cstdint>
#include <vector>

#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

// The permutation that sorts `p` along a Morton curve of cells of side `cell` (m):
// order[new_slot] = old_slot. Particles in one cell keep their relative order, so the
// result is a deterministic function of the positions and the current order.
std::vector<std::uint32_t> morton_order(const ParticleArrays& p, double cell);

// True when `order` is 0, 1, ..., n-1.
bool is_identity(const std::vector<std::uint32_t>& order);

// v_new[k] = v_old[order[k]], in place (one scratch copy).
template <typename T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  if (v.empty()) return;
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

// Every array of `p`.
void apply_order(ParticleArrays& p, const std::vector<std::uint32_t>& order);

// out[ids[k]] = slotted[k]: slot order back to the caller's order.
template <typename T>
void to_caller_order(const std::vector<T>& slotted, const std::vector<std::uint32_t>& ids,
                     std::vector<T>& out) {
  out.resize(slotted.size());
  for (std::size_t k = 0; k < ids.size(); ++k) out[ids[k]] = slotted[k];
}

// out[k] = caller[ids[k]]: the caller's order into slot order.
template <typename T>
void to_slot_order(const std::vector<T>& caller, const std::vector<std::uint32_t>& ids,
                   std::vector<T>& out) {
  out.resize(caller.size());
  for (std::size_t k = 0; k < ids.size(); ++k) out[k] = caller[ids[k]];
}

void to_caller_order(const ParticleArrays& slotted, const std::vector<std::uint32_t>& ids,
                     ParticleArrays& out);
void to_slot_order(const ParticleArrays& caller, const std::vector<std::uint32_t>& ids,
                   ParticleArrays& out);

}  // namespace tidalfrag::dem
