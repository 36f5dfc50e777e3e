#pragma once
// Morton (Z-order) keys: 21 bits per axis interleaved into 63 bits, so that sorting by
// key lays the particles out octree-node by octree-node (each node is a contiguous
// range of the sorted particles at every level).
#include <cstdint>

namespace tidalfrag::dem::detail {

inline constexpr int morton_levels = 21;

// Spreads the low 21 bits of v so that bit k moves to bit 3k.
inline std::uint64_t spread_bits_3d(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x1f00000000ffffULL;
  v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}

// Octant digit convention: bit 2 = x, bit 1 = y, bit 0 = z.
inline std::uint64_t morton_key(std::uint32_t qx, std::uint32_t qy, std::uint32_t qz) {
  return (spread_bits_3d(qx) << 2) | (spread_bits_3d(qy) << 1) | spread_bits_3d(qz);
}

// The 3-bit child octant of `key` below tree level `level` (root = level 0).
inline unsigned octant_at_level(std::uint64_t key, int level) {
  return static_cast<unsigned>((key >> (3 * (morton_levels - 1 - level))) & 7u);
}

}  // namespace tidalfrag::dem::detail
