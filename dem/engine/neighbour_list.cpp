#include "dem/engine/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace tidalfrag::dem {
namespace {

constexpr int kBits = 21;  // cell coordinates per axis; 2^21 cells of ~10 m = 20,000 km
constexpr std::int64_t kMaxCell = (std::int64_t{1} << kBits) - 1;

std::uint64_t cell_key(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return static_cast<std::uint64_t>(ix) | (static_cast<std::uint64_t>(iy) << kBits) |
         (static_cast<std::uint64_t>(iz) << (2 * kBits));
}

}  // namespace

void NeighbourList::build(const ParticleArrays& p, double skin, int threads, const std::uint32_t* ids) {
  const std::size_t n = p.size();
  if (n >= second_flag) throw std::invalid_argument("NeighbourList: at most 2^31 - 1 particles");
  skin_ = skin;
  first.clear();
  second.clear();
  offset.assign(n + 1, 0);
  incident.clear();
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
  built_ = true;
  if (n == 0) return;

  double lo[3] = {p.x[0], p.y[0], p.z[0]};
  double hi[3] = {lo[0], lo[1], lo[2]};
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo[0] = std::min(lo[0], p.x[i]); hi[0] = std::max(hi[0], p.x[i]);
    lo[1] = std::min(lo[1], p.y[i]); hi[1] = std::max(hi[1], p.y[i]);
    lo[2] = std::min(lo[2], p.z[i]); hi[2] = std::max(hi[2], p.z[i]);
    r_max = std::max(r_max, p.radius[i]);
  }
  const double h = 2.0 * r_max + skin;
  // Blocks of two cells: condition (b) of the block test then allows 2 r_max + 2 skin
  // of relative drift between far blocks, and rotation within a block stays small.
  blocks_.reset(x0_, y0_, z0_, 2.0 * h, skin, r_max, threads);
  for (int a = 0; a < 3; ++a) {
    if ((hi[a] - lo[a]) / h > static_cast<double>(kMaxCell))
      throw std::runtime_error("NeighbourList: particles spread over " +
                               std::to_string(hi[a] - lo[a]) + " m on axis " + std::to_string(a) +
                               ", more than 2^21 cells of " + std::to_string(h) +
                               " m; remove escaped particles or split the run");
  }

  std::vector<std::int64_t> cx(n), cy(n), cz(n);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    cx[i] = static_cast<std::int64_t>((p.x[i] - lo[0]) / h);
    cy[i] = static_cast<std::int64_t>((p.y[i] - lo[1]) / h);
    cz[i] = static_cast<std::int64_t>((p.z[i] - lo[2]) / h);
    key[i] = cell_key(cx[i], cy[i], cz[i]);
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  std::vector<std::uint64_t> cell_keys;
  std::vector<std::uint32_t> cell_start;
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0 || key[order[k]] != key[order[k - 1]]) {
      cell_keys.push_back(key[order[k]]);
      cell_start.push_back(static_cast<std::uint32_t>(k));
    }
  }
  cell_start.push_back(static_cast<std::uint32_t>(n));

  const int nthreads = std::max(1, threads);
  std::vector<std::vector<std::uint32_t>> out_first(nthreads), out_second(nthreads);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    // Contiguous i ranges per thread keep the concatenated output sorted by i.
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    auto& f = out_first[t];
    auto& s = out_second[t];
    std::vector<std::uint32_t> found;
    for (std::size_t i = begin; i < end; ++i) {
      found.clear();
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dx = -1; dx <= 1; ++dx) {
            const std::int64_t ix = cx[i] + dx, iy = cy[i] + dy, iz = cz[i] + dz;
            if (ix < 0 || iy < 0 || iz < 0 || ix > kMaxCell || iy > kMaxCell || iz > kMaxCell)
              continue;
            const std::uint64_t k = cell_key(ix, iy, iz);
            const auto it = std::lower_bound(cell_keys.begin(), cell_keys.end(), k);
            if (it == cell_keys.end() || *it != k) continue;
            const std::size_t c = static_cast<std::size_t>(it - cell_keys.begin());
            for (std::uint32_t m = cell_start[c]; m < cell_start[c + 1]; ++m) {
              const std::uint32_t j = order[m];
              if (j <= i) continue;
              const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i], ez = p.z[j] - p.z[i];
              const double reach = p.radius[i] + p.radius[j] + skin;
              if (ex * ex + ey * ey + ez * ez < reach * reach) found.push_back(j);
            }
          }
      std::sort(found.begin(), found.end());
      const auto id_of = [ids](std::uint32_t k) { return ids ? ids[k] : k; };
      for (std::uint32_t j : found) {
        const bool keep = id_of(static_cast<std::uint32_t>(i)) < id_of(j);
        f.push_back(keep ? static_cast<std::uint32_t>(i) : j);
        s.push_back(keep ? j : static_cast<std::uint32_t>(i));
      }
    }
  }
  std::size_t total = 0;
  for (const auto& f : out_first) total += f.size();
  first.reserve(total);
  second.reserve(total);
  for (int t = 0; t < nthreads; ++t) {
    first.insert(first.end(), out_first[t].begin(), out_first[t].end());
    second.insert(second.end(), out_second[t].begin(), out_second[t].end());
  }

  for (std::size_t k = 0; k < total; ++k) {
    ++offset[first[k] + 1];
    ++offset[second[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
  incident.resize(2 * total);
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t k = 0; k < total; ++k) {
    incident[fill[first[k]]++] = static_cast<std::uint32_t>(k);
    incident[fill[second[k]]++] = static_cast<std::uint32_t>(k) | second_flag;
  }
  // By increasing partner id (a fixed summation order for each particle's forces).
  const auto partner_id = [&](std::uint32_t entry) {
    const std::uint32_t k = entry & ~second_flag;
    const std::uint32_t other = (entry & second_flag) ? first[k] : second[k];
    return ids ? ids[other] : other;
  };
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    auto* b = incident.data() + offset[i];
    auto* e = incident.data() + offset[i + 1];
    // Insertion sort: a handful of entries, mostly in order already.
    for (auto* a = b + 1; a < e; ++a) {
      const std::uint32_t v = *a;
      const std::uint32_t key = partner_id(v);
      auto* c = a;
      while (c > b && partner_id(*(c - 1)) > key) {
        *c = *(c - 1);
        --c;
      }
      *c = v;
    }
  }
}

bool NeighbourList::needs_rebuild(const ParticleArrays& p, int threads) const {
  if (!built_ || x0_.size() != p.size()) return true;
  return !blocks_.valid(p, x0_, y0_, z0_, threads);
}

}  // namespace tidalfrag::dem
