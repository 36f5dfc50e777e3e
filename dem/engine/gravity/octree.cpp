#include "dem/engine/gravity/octree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dem/engine/gravity/morton.hpp"

namespace tidalfrag::dem::detail {
namespace {

// Quadrupole of a point mass m at offset d from the expansion centre, added to q
// (traceless form, so the potential term is q_ij d_i d_j / (2 r^5)).
void add_point_quadrupole(OctreeNode& q, double m, double dx, double dy, double dz) {
  const double d2 = dx * dx + dy * dy + dz * dz;
  q.q_xx += m * (3.0 * dx * dx - d2);
  q.q_yy += m * (3.0 * dy * dy - d2);
  q.q_zz += m * (3.0 * dz * dz - d2);
  q.q_xy += m * 3.0 * dx * dy;
  q.q_xz += m * 3.0 * dx * dz;
  q.q_yz += m * 3.0 * dy * dz;
}

}  // namespace

void Octree::build(const GravitySources& s, double opening_angle, std::size_t leaf_size,
                   bool quadrupole) {
  if (s.n >= std::numeric_limits<std::uint32_t>::max() / 2) {
    throw std::invalid_argument("tree gravity: " + std::to_string(s.n) +
                                " particles exceed the 32-bit node/particle index range");
  }
  sort_by_morton_key(s);
  split_nodes(leaf_size);
  compute_moments(opening_angle, quadrupole);
}

void Octree::sort_by_morton_key(const GravitySources& s) {
  const std::size_t n = s.n;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest(),
                  std::numeric_limits<double>::lowest()};
  max_radius_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo[0] = std::min(lo[0], s.x[i]); hi[0] = std::max(hi[0], s.x[i]);
    lo[1] = std::min(lo[1], s.y[i]); hi[1] = std::max(hi[1], s.y[i]);
    lo[2] = std::min(lo[2], s.z[i]); hi[2] = std::max(hi[2], s.z[i]);
    max_radius_ = std::max(max_radius_, s.radius[i]);
  }
  if (n == 0) { lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0.0; }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  // A cube slightly larger than the bounding box, so the top coordinate quantises
  // inside the grid; any positive side works when all particles coincide.
  side_ = extent > 0.0 ? extent * (1.0 + 1e-9) : 1.0;
  for (int a = 0; a < 3; ++a) origin_[a] = lo[a];

  const double cells = static_cast<double>(1u << morton_levels);
  const double scale = cells / side_;
  const auto quantise = [&](double v, double o) {
    const double q = std::floor((v - o) * scale);
    return static_cast<std::uint32_t>(std::clamp(q, 0.0, cells - 1.0));
  };
  keys_.resize(n);
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    keys_[i] = morton_key(quantise(s.x[i], origin_[0]), quantise(s.y[i], origin_[1]),
                          quantise(s.z[i], origin_[2]));
    order_[i] = static_cast<std::uint32_t>(i);
  }

  // LSD radix sort, 11-bit digits (6 passes cover 63 bits). Stable, so equal keys
  // keep input order and the layout is deterministic.
  constexpr int digit_bits = 11;
  constexpr std::size_t buckets = std::size_t{1} << digit_bits;
  keys_tmp_.resize(n);
  order_tmp_.resize(n);
  std::vector<std::uint32_t> count(buckets);
  for (int shift = 0; shift < 3 * morton_levels; shift += digit_bits) {
    std::fill(count.begin(), count.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) ++count[(keys_[i] >> shift) & (buckets - 1)];
    if (n > 0 && count[(keys_[0] >> shift) & (buckets - 1)] == n) continue;  // one bucket
    std::uint32_t running = 0;
    for (auto& c : count) { const std::uint32_t k = c; c = running; running += k; }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t dst = count[(keys_[i] >> shift) & (buckets - 1)]++;
      keys_tmp_[dst] = keys_[i];
      order_tmp_[dst] = order_[i];
    }
    keys_.swap(keys_tmp_);
    order_.swap(order_tmp_);
  }

  // Equal keys (sources closer than a 2^-21 cell of the box) in id order, so the layout
  // does not depend on the order the sources came in.
  if (s.id) {
    for (std::size_t a = 0; a < n;) {
      std::size_t b = a + 1;
      while (b < n && keys_[b] == keys_[a]) ++b;
      if (b - a > 1)
        std::sort(order_.begin() + a, order_.begin() + b,
                  [&](std::uint32_t u, std::uint32_t v) { return s.id[u] < s.id[v]; });
      a = b;
    }
  }

  x_.resize(n); y_.resize(n); z_.resize(n); m_.resize(n); r_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t j = order_[i];
    x_[i] = s.x[j]; y_[i] = s.y[j]; z_[i] = s.z[j]; m_[i] = s.mass[j]; r_[i] = s.radius[j];
  }
}

void Octree::split_nodes(std::size_t leaf_size) {
  nodes_.clear();
  boxes_.clear();
  const std::uint32_t n = static_cast<std::uint32_t>(keys_.size());
  if (n == 0) return;
  constexpr std::uint32_t no_parent = std::numeric_limits<std::uint32_t>::max();
  struct Pending {
    std::uint32_t begin, end, parent;
    int level;
    NodeBox box;
  };
  std::vector<Pending> pending;
  pending.push_back({0, n, no_parent, 0, {origin_[0], origin_[1], origin_[2], side_, no_parent}});
  while (!pending.empty()) {
    const Pending p = pending.back();
    pending.pop_back();
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    OctreeNode node{};
    node.begin = p.begin;
    node.end = p.end;
    node.leaf = (p.end - p.begin <= leaf_size || p.level >= morton_levels) ? 1u : 0u;
    nodes_.push_back(node);
    NodeBox box = p.box;
    box.parent = p.parent;
    boxes_.push_back(box);
    if (node.leaf) continue;

    // Within a node's range the octant digit of the next level is non-decreasing.
    std::uint32_t bounds[9];
    bounds[0] = p.begin;
    bounds[8] = p.end;
    for (unsigned o = 0; o < 7; ++o) {
      const auto* first = keys_.data() + bounds[o];
      const auto* last = keys_.data() + p.end;
      const auto* cut = std::partition_point(first, last, [&](std::uint64_t k) {
        return octant_at_level(k, p.level) <= o;
      });
      bounds[o + 1] = static_cast<std::uint32_t>(cut - keys_.data());
    }
    // Pushed in reverse so octant 0 is popped next: pre-order, first child = index + 1.
    const double half = 0.5 * p.box.side;
    for (int o = 7; o >= 0; --o) {
      if (bounds[o + 1] == bounds[o]) continue;
      NodeBox child{p.box.lx + half * ((o >> 2) & 1), p.box.ly + half * ((o >> 1) & 1),
                    p.box.lz + half * (o & 1), half, index};
      pending.push_back({bounds[o], bounds[o + 1], index, p.level + 1, child});
    }
  }

  // Children follow their parent in pre-order, so a reverse sweep sees every subtree
  // complete before its parent.
  subtree_size_.assign(nodes_.size(), 1u);
  for (std::size_t i = nodes_.size(); i-- > 1;) subtree_size_[boxes_[i].parent] += subtree_size_[i];
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    nodes_[i].next = static_cast<std::uint32_t>(i) + subtree_size_[i];
  }
}

void Octree::compute_moments(double opening_angle, bool quadrupole) {
  const std::size_t count = nodes_.size();
  b_max_.assign(count, 0.0);
  r_max_.assign(count, 0.0);
  for (std::size_t i = count; i-- > 0;) {
    OctreeNode& node = nodes_[i];
    const NodeBox& box = boxes_[i];
    const double cx = box.lx + 0.5 * box.side, cy = box.ly + 0.5 * box.side,
                 cz = box.lz + 0.5 * box.side;
    double mass = 0.0, mx = 0.0, my = 0.0, mz = 0.0;
    if (node.leaf) {
      for (std::uint32_t j = node.begin; j < node.end; ++j) {
        mass += m_[j]; mx += m_[j] * x_[j]; my += m_[j] * y_[j]; mz += m_[j] * z_[j];
      }
    } else {
      for (std::uint32_t c = static_cast<std::uint32_t>(i) + 1; c < node.next; c = nodes_[c].next) {
        const OctreeNode& ch = nodes_[c];
        mass += ch.mass; mx += ch.mass * ch.com_x; my += ch.mass * ch.com_y; mz += ch.mass * ch.com_z;
      }
    }
    // A massless node exerts no force; its box centre is as good a centre as any.
    node.mass = mass;
    node.com_x = mass > 0.0 ? mx / mass : cx;
    node.com_y = mass > 0.0 ? my / mass : cy;
    node.com_z = mass > 0.0 ? mz / mass : cz;

    double b_max = 0.0, r_max = 0.0;
    if (node.leaf) {
      for (std::uint32_t j = node.begin; j < node.end; ++j) {
        const double dx = x_[j] - node.com_x, dy = y_[j] - node.com_y, dz = z_[j] - node.com_z;
        if (quadrupole) add_point_quadrupole(node, m_[j], dx, dy, dz);
        b_max = std::max(b_max, std::sqrt(dx * dx + dy * dy + dz * dz));
        r_max = std::max(r_max, r_[j]);
      }
    } else {
      for (std::uint32_t c = static_cast<std::uint32_t>(i) + 1; c < node.next; c = nodes_[c].next) {
        const OctreeNode& ch = nodes_[c];
        const double dx = ch.com_x - node.com_x, dy = ch.com_y - node.com_y,
                     dz = ch.com_z - node.com_z;
        if (quadrupole) {
          // Parallel-axis shift of the child's quadrupole to the parent's centre of mass.
          node.q_xx += ch.q_xx; node.q_xy += ch.q_xy; node.q_xz += ch.q_xz;
          node.q_yy += ch.q_yy; node.q_yz += ch.q_yz; node.q_zz += ch.q_zz;
          add_point_quadrupole(node, ch.mass, dx, dy, dz);
        }
        b_max = std::max(b_max, std::sqrt(dx * dx + dy * dy + dz * dz) + b_max_[c]);
        r_max = std::max(r_max, r_max_[c]);
      }
    }
    b_max_[i] = b_max;
    r_max_[i] = r_max;

    // Barnes (1994) offset-corrected opening criterion d > l/theta + delta, delta the
    // centre of mass's offset from the box centre: plain l/theta fails badly when the
    // mass sits in a corner of its box. (b_max/theta, Salmon & Warren 1994, was tried:
    // about 1.5x cheaper, but RMS force error 1.0e-3 at theta = 0.5, N = 1e4: no margin.)
    const double ox = node.com_x - cx, oy = node.com_y - cy, oz = node.com_z - cz;
    const double delta = std::sqrt(ox * ox + oy * oy + oz * oz);
    const double open = box.side / opening_angle + delta;
    const double contact = b_max + r_max + max_radius_;
    node.accept_distance = std::max(open, contact);
  }
}

}  // namespace tidalfrag::dem::detail
