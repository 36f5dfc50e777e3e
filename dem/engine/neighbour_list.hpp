#pragma once
// Verlet pair list built from a hashed cell list (O(N)). Cells are sized by the
// largest contact-plus-skin distance 2 r_max + skin, so any radius ratio (1:3 or
// wider) finds every pair; the list holds every pair within r_i + r_j + skin. It stays
// valid while no particle has moved more than skin/2 since the last build, or, past
// that, while the particles' motion relative to their neighbourhood is small enough
// (dem/engine/block_displacement_check.hpp: a fragment drifting with the debris string keeps
// its list), so no contact can start between rebuilds.
//
// Indices are the engine's slots (dem/engine/spatial_order.hpp); `ids` names the particle in
// each slot. A pair is oriented by ids (first = the lower id) and each particle's
// incident pairs are listed by increasing partner id, so the forces and their per-particle
// sums come out bit for bit the same whatever order the slots are in.
#include <cstdint>
#include <vector>

#include "dem/engine/block_displacement_check.hpp"
#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

class NeighbourList {
 public:
  // Builds the list; the pairs come out in slot order (by the lower slot, then the
  // higher), whatever the thread count. ids == nullptr: slot k holds particle k.
  void build(const ParticleArrays& p, double skin, int threads, const std::uint32_t* ids = nullptr);
  // True when a contact could start between particles the list does not hold: some
  // particle has moved more than skin/2 since the last build and the block test
  // (dem/engine/block_displacement_check.hpp) cannot rule it out; or there is no list yet.
  bool needs_rebuild(const ParticleArrays& p, int threads) const;
  // The most threads needs_rebuild() is called with from now on (the engine's count
  // changed between builds): sizes the block test's per-thread scratch.
  void set_threads(int threads) { blocks_.set_threads(threads); }
  // Blocks of the relative-displacement test (for diagnostics and tests).
  std::size_t displacement_blocks() const { return blocks_.block_count(); }

  std::size_t pair_count() const { return first.size(); }
  double skin() const { return skin_; }

  std::vector<std::uint32_t> first, second;  // pair k = (first[k], second[k]), ids[first] < ids[second]
  // Per-particle incidence in CSR form, by increasing partner id: entries
  // [offset[i], offset[i+1]) of `incident` are pair indices, with bit 31 set when i is
  // the pair's second particle.
  std::vector<std::uint32_t> offset, incident;
  static constexpr std::uint32_t second_flag = 0x80000000u;

 private:
  double skin_ = 0.0;
  bool built_ = false;
  std::vector<double> x0_, y0_, z0_;  // positions at the last build
  BlockDisplacementCheck blocks_;
};

}  // namespace tidalfrag::dem
