#pragma once
// When a Verlet list is still valid although some sphere has moved more than skin/2.
//
// The list holds every pair closer than r_i + r_j + skin at its build. With d_i the
// displacement of sphere i since then, an unlisted pair can touch only if
// |d_j - d_i| > skin, and a pair that was at least L apart only if
// |d_j - d_i| > L - 2 r_max. What matters is relative motion: a fragment drifting
// along the debris string carries its spheres together, however far it goes.
//
// The spheres are grouped by their build positions into cubic blocks of edge L. Each
// block takes the displacement D_B of one of its spheres as its reference and
// E_B = max |d_i - D_B| over its spheres. For i in B and j in B':
//   |d_j - d_i| <= E_B + E_B' + |D_B - D_B'|.
// The list is valid while
//   (0) no sphere has moved more than skin/2 (the classic Verlet test), or both of
//   (a) for every pair of blocks that touch or coincide: E_B + E_B' + |D_B - D_B'| < skin;
//   (b) for all other pairs of blocks (build distance >= L):
//       2 max E + 2 max |D_B - D_0| < L - 2 r_max.
// (0) and (a)+(b) are each sufficient, so the test can only rebuild early, never late.
#include <cstdint>
#include <vector>

#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

class BlockDisplacementCheck {
 public:
  // At a list build: blocks of edge `block_edge` over the build positions x0 (which
  // the caller keeps and passes again to valid()); `r_max` the largest radius;
  // `threads` the most valid() will be called with.
  void reset(const std::vector<double>& x0, const std::vector<double>& y0, const std::vector<double>& z0,
             double block_edge, double skin, double r_max, int threads);
  // True when no unlisted pair can touch at the positions of `p` (same slots as x0).
  bool valid(const ParticleArrays& p, const std::vector<double>& x0, const std::vector<double>& y0,
             const std::vector<double>& z0, int threads) const;
  std::size_t block_count() const { return reference_.size(); }
  // The most threads valid() is called with from now on (between resets, when the
  // engine's count changes); resizes the per-thread scratch.
  void set_threads(int threads);

 private:
  double edge_ = 0.0, skin_ = 0.0, r_max_ = 0.0;
  int threads_ = 1;
  std::vector<std::uint32_t> block_of_;   // per sphere
  std::vector<std::uint32_t> reference_;  // per block: the sphere whose displacement is D_B
  std::vector<std::uint32_t> touching_a_, touching_b_;  // block pairs that touch or coincide (a <= b)
  // Scratch, sized at reset (valid() allocates nothing).
  mutable std::vector<double> dx_, dy_, dz_, spread_;  // D_B per block; E_B^2 per thread and block
};

}  // namespace tidalfrag::dem
