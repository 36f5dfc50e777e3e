#include "dem/engine/block_displacement_check.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace tidalfrag::dem {
namespace {

constexpr int kBits = 21;
constexpr std::int64_t kMaxBlock = (std::int64_t{1} << kBits) - 1;

std::uint64_t block_key(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return static_cast<std::uint64_t>(ix) | (static_cast<std::uint64_t>(iy) << kBits) |
         (static_cast<std::uint64_t>(iz) << (2 * kBits));
}

}  // namespace

void BlockDisplacementCheck::reset(const std::vector<double>& x0, const std::vector<double>& y0,
                                   const std::vector<double>& z0, double block_edge, double skin, double r_max,
                                   int threads) {
  if (!(block_edge > 0.0)) throw std::invalid_argument("BlockDisplacementCheck: block edge must be > 0");
  edge_ = block_edge;
  skin_ = skin;
  r_max_ = r_max;
  threads_ = std::max(1, threads);
  const std::size_t n = x0.size();
  block_of_.assign(n, 0);
  reference_.clear();
  touching_a_.clear();
  touching_b_.clear();
  if (n == 0) return;
  double lo[3] = {x0[0], y0[0], z0[0]};
  for (std::size_t i = 0; i < n; ++i) {
    lo[0] = std::min(lo[0], x0[i]);
    lo[1] = std::min(lo[1], y0[i]);
    lo[2] = std::min(lo[2], z0[i]);
  }
  std::vector<std::int64_t> bx(n), by(n), bz(n);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    bx[i] = std::min(kMaxBlock, static_cast<std::int64_t>((x0[i] - lo[0]) / edge_));
    by[i] = std::min(kMaxBlock, static_cast<std::int64_t>((y0[i] - lo[1]) / edge_));
    bz[i] = std::min(kMaxBlock, static_cast<std::int64_t>((z0[i] - lo[2]) / edge_));
    key[i] = block_key(bx[i], by[i], bz[i]);
  }
  // Blocks are indexed by their sorted keys; the clamp to kMaxBlock merges far blocks,
  // which only makes them larger than L (condition (b) then still holds: their
  // spheres are still at least L apart from every non-adjacent block's).
  std::vector<std::uint64_t> keys = key;
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  const std::size_t m = keys.size();
  reference_.assign(m, static_cast<std::uint32_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto b = static_cast<std::uint32_t>(std::lower_bound(keys.begin(), keys.end(), key[i]) - keys.begin());
    block_of_[i] = b;
    if (reference_[b] == n) reference_[b] = static_cast<std::uint32_t>(i);
  }
  // Each block with itself and with the occupied ones among its 13 forward neighbours.
  for (std::size_t b = 0; b < m; ++b) {
    const std::uint32_t r = reference_[b];
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          if (std::make_tuple(dz, dy, dx) < std::make_tuple(std::int64_t{0}, std::int64_t{0}, std::int64_t{0}))
            continue;
          const std::int64_t ix = bx[r] + dx, iy = by[r] + dy, iz = bz[r] + dz;
          if (ix < 0 || iy < 0 || iz < 0 || ix > kMaxBlock || iy > kMaxBlock || iz > kMaxBlock) continue;
          const auto it = std::lower_bound(keys.begin(), keys.end(), block_key(ix, iy, iz));
          if (it == keys.end() || *it != block_key(ix, iy, iz)) continue;
          touching_a_.push_back(static_cast<std::uint32_t>(b));
          touching_b_.push_back(static_cast<std::uint32_t>(it - keys.begin()));
        }
  }
  dx_.assign(m, 0.0);
  dy_.assign(m, 0.0);
  dz_.assign(m, 0.0);
  spread_.assign(static_cast<std::size_t>(threads_) * m, 0.0);
}

void BlockDisplacementCheck::set_threads(int threads) {
  threads_ = std::max(1, threads);
  spread_.assign(static_cast<std::size_t>(threads_) * reference_.size(), 0.0);
}

bool BlockDisplacementCheck::valid(const ParticleArrays& p, const std::vector<double>& x0,
                                   const std::vector<double>& y0, const std::vector<double>& z0,
                                   int threads) const {
  const std::size_t n = p.size(), m = reference_.size();
  if (n != block_of_.size()) return false;
  if (n == 0) return true;
  for (std::size_t b = 0; b < m; ++b) {
    const std::uint32_t r = reference_[b];
    dx_[b] = p.x[r] - x0[r];
    dy_[b] = p.y[r] - y0[r];
    dz_[b] = p.z[r] - z0[r];
  }
  // E_B^2 per thread, then the largest over threads into the first row.
  const int nt_max = std::min(std::max(1, threads), threads_);
  std::fill(spread_.begin(), spread_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(nt_max) * m), 0.0);
  double moved2 = 0.0;  // max |d_i|^2
#pragma omp parallel num_threads(nt_max) reduction(max : moved2)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    double* e = spread_.data() + t * m;
    for (std::size_t i = n * t / nt; i < n * (t + 1) / nt; ++i) {
      const std::uint32_t b = block_of_[i];
      const double ux = p.x[i] - x0[i], uy = p.y[i] - y0[i], uz = p.z[i] - z0[i];
      moved2 = std::max(moved2, ux * ux + uy * uy + uz * uz);
      const double ex = ux - dx_[b], ey = uy - dy_[b], ez = uz - dz_[b];
      e[b] = std::max(e[b], ex * ex + ey * ey + ez * ez);
    }
  }
  // (0): nothing moved more than skin/2, so |d_j - d_i| <= skin for every pair.
  if (moved2 <= 0.25 * skin_ * skin_) return true;
  for (int t = 1; t < nt_max; ++t)
    for (std::size_t b = 0; b < m; ++b)
      spread_[b] = std::max(spread_[b], spread_[static_cast<std::size_t>(t) * m + b]);
  double e_max = 0.0, d_max2 = 0.0;
  for (std::size_t b = 0; b < m; ++b) {
    spread_[b] = std::sqrt(spread_[b]);
    e_max = std::max(e_max, spread_[b]);
    const double ex = dx_[b] - dx_[0], ey = dy_[b] - dy_[0], ez = dz_[b] - dz_[0];
    d_max2 = std::max(d_max2, ex * ex + ey * ey + ez * ez);
  }
  // (b): blocks that do not touch were at least L apart.
  if (!(2.0 * e_max + 2.0 * std::sqrt(d_max2) < edge_ - 2.0 * r_max_)) return false;
  // (a): blocks that touch or coincide: |D_B - D_B'| < skin - E_B - E_B', squared.
  int failed = 0;
  const std::size_t pairs = touching_a_.size();
  for (std::size_t k = 0; k < pairs; ++k) {
    const std::uint32_t a = touching_a_[k], b = touching_b_[k];
    const double room = skin_ - spread_[a] - spread_[b];
    const double ex = dx_[b] - dx_[a], ey = dy_[b] - dy_[a], ez = dz_[b] - dz_[a];
    failed |= !(room > 0.0 && ex * ex + ey * ey + ez * ez < room * room);
  }
  return failed == 0;
}

}  // namespace tidalfrag::dem
