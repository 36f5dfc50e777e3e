#include "dem/engine/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dem/engine/gravity/morton.hpp"

namespace tidalfrag::dem {
namespace {

template <typename F>
void for_each_array(ParticleArrays& p, F f) {
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.radius, &p.mass, &p.inertia})
    f(*v);
}

}  // namespace

std::vector<std::uint32_t> morton_order(const ParticleArrays& p, double cell) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n < 2 || !(cell > 0.0)) return order;
  double lo[3] = {p.x[0], p.y[0], p.z[0]};
  for (std::size_t i = 1; i < n; ++i) {
    lo[0] = std::min(lo[0], p.x[i]);
    lo[1] = std::min(lo[1], p.y[i]);
    lo[2] = std::min(lo[2], p.z[i]);
  }
  // Cells past 2^21 per axis (escaped particles far away) share the last cell: they
  // lose locality, not correctness.
  const double top = static_cast<double>((1u << detail::morton_levels) - 1);
  const auto quantise = [&](double v, double o) {
    return static_cast<std::uint32_t>(std::min(top, std::floor((v - o) / cell)));
  };
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i)
    key[i] = detail::morton_key(quantise(p.x[i], lo[0]), quantise(p.y[i], lo[1]), quantise(p.z[i], lo[2]));
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

bool is_identity(const std::vector<std::uint32_t>& order) {
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) return false;
  return true;
}

void apply_order(ParticleArrays& p, const std::vector<std::uint32_t>& order) {
  for_each_array(p, [&](std::vector<double>& v) { apply_order(v, order); });
}

namespace {

// out.<array> = f(in.<array>) for every array, in one fixed order.
template <typename F>
void map_arrays(const ParticleArrays& in, ParticleArrays& out, F f) {
  out.resize(in.size());
  const std::vector<double>* src[] = {&in.x, &in.y, &in.z, &in.vx, &in.vy, &in.vz,
                                      &in.wx, &in.wy, &in.wz, &in.radius, &in.mass, &in.inertia};
  std::size_t a = 0;
  for_each_array(out, [&](std::vector<double>& v) { f(*src[a++], v); });
}

}  // namespace

void to_caller_order(const ParticleArrays& slotted, const std::vector<std::uint32_t>& ids, ParticleArrays& out) {
  map_arrays(slotted, out, [&](const std::vector<double>& in, std::vector<double>& v) { to_caller_order(in, ids, v); });
}

void to_slot_order(const ParticleArrays& caller, const std::vector<std::uint32_t>& ids, ParticleArrays& out) {
  map_arrays(caller, out, [&](const std::vector<double>& in, std::vector<double>& v) { to_slot_order(in, ids, v); });
}

}  // namespace tidalfrag::dem
