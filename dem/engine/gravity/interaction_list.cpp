#include "dem/engine/gravity/interaction_list.hpp"

#include <algorithm>
#include <cmath>

namespace tidalfrag::dem::detail {

void InteractionList::reserve(std::size_t nodes, std::size_t particles) {
  if (nodes > mass.size()) {
    const std::size_t grown = std::max(nodes, 2 * mass.size());
    for (auto* v : {&cx, &cy, &cz, &mass, &qxx, &qxy, &qxz, &qyy, &qyz, &qzz}) v->resize(grown);
  }
  if (particles > pm.size()) {
    const std::size_t grown = std::max(particles, 2 * pm.size());
    for (auto* v : {&px, &py, &pz, &pm, &pr}) v->resize(grown);
    index.resize(grown);
  }
}

void gather_interactions(const Octree& tree, std::uint32_t begin, std::uint32_t end,
                         InteractionList& list) {
  const double* x = tree.x();
  const double* y = tree.y();
  const double* z = tree.z();
  const double* m = tree.mass();
  const double* r = tree.radius();
  double lo[3] = {x[begin], y[begin], z[begin]};
  double hi[3] = {x[begin], y[begin], z[begin]};
  for (std::uint32_t i = begin; i < end; ++i) {
    lo[0] = std::min(lo[0], x[i]); hi[0] = std::max(hi[0], x[i]);
    lo[1] = std::min(lo[1], y[i]); hi[1] = std::max(hi[1], y[i]);
    lo[2] = std::min(lo[2], z[i]); hi[2] = std::max(hi[2], z[i]);
  }
  const double gx = 0.5 * (lo[0] + hi[0]), gy = 0.5 * (lo[1] + hi[1]), gz = 0.5 * (lo[2] + hi[2]);
  const double group_radius =
      0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                      (hi[2] - lo[2]) * (hi[2] - lo[2]));

  const auto& nodes = tree.nodes();
  const auto count = static_cast<std::uint32_t>(nodes.size());
  std::size_t nc = 0, pc = 0;
  list.reserve(64, 256);
  std::uint32_t k = 0;
  while (k < count) {
    const OctreeNode& nd = nodes[k];
    const double dx = gx - nd.com_x, dy = gy - nd.com_y, dz = gz - nd.com_z;
    const double reach = nd.accept_distance + group_radius;
    if (dx * dx + dy * dy + dz * dz > reach * reach) {
      if (nc == list.mass.size()) list.reserve(nc + 1, 0);
      list.cx[nc] = nd.com_x; list.cy[nc] = nd.com_y; list.cz[nc] = nd.com_z;
      list.mass[nc] = nd.mass;
      list.qxx[nc] = nd.q_xx; list.qxy[nc] = nd.q_xy; list.qxz[nc] = nd.q_xz;
      list.qyy[nc] = nd.q_yy; list.qyz[nc] = nd.q_yz; list.qzz[nc] = nd.q_zz;
      ++nc;
      k = nd.next;
    } else if (nd.leaf) {
      const std::size_t span = nd.end - nd.begin;
      if (pc + span > list.pm.size()) list.reserve(0, pc + span);
      // Leaves hold a handful of particles: a plain loop beats memmove calls here.
      for (std::uint32_t j = nd.begin; j < nd.end; ++j, ++pc) {
        list.px[pc] = x[j]; list.py[pc] = y[j]; list.pz[pc] = z[j];
        list.pm[pc] = m[j]; list.pr[pc] = r[j];
        list.index[pc] = j;
      }
      k = nd.next;
    } else {
      ++k;  // open: the first child follows in pre-order
    }
  }
  list.node_count = nc;
  list.particle_count = pc;
}

// Multipole of a node at offset d = x_i - com (Binney & Tremaine 2008, eq. 2.95 to
// l = 2 with traceless Q):
//   phi = -G [ M/|d| + d.Q.d / (2 |d|^5) ]
//   a   = -G M d/|d|^3 + G [ Q.d/|d|^5 - (5/2) (d.Q.d) d/|d|^7 ]
// Leaf particles use the softened pair kernel of softened_kernel.hpp, written here
// with both branches evaluated and one selected so the loop vectorises.
namespace {

inline __attribute__((always_inline)) FieldAtTarget field_at_target(
    const InteractionList& list, const Octree& tree, std::uint32_t i,
                              bool quadrupole) {
  const double xi = tree.x()[i], yi = tree.y()[i], zi = tree.z()[i], ri = tree.radius()[i];
  FieldAtTarget f;
  double ax = 0.0, ay = 0.0, az = 0.0, phi = 0.0;

  const std::size_t nn = list.node_count;
  const double* __restrict cx = list.cx.data();
  const double* __restrict cy = list.cy.data();
  const double* __restrict cz = list.cz.data();
  const double* __restrict cm = list.mass.data();
  if (quadrupole) {
    const double* __restrict qxx = list.qxx.data();
    const double* __restrict qxy = list.qxy.data();
    const double* __restrict qxz = list.qxz.data();
    const double* __restrict qyy = list.qyy.data();
    const double* __restrict qyz = list.qyz.data();
    const double* __restrict qzz = list.qzz.data();
#pragma omp simd reduction(+ : ax, ay, az, phi)
    for (std::size_t k = 0; k < nn; ++k) {
      const double dx = xi - cx[k], dy = yi - cy[k], dz = zi - cz[k];
      const double inv_d2 = 1.0 / (dx * dx + dy * dy + dz * dz);
      const double inv_d = std::sqrt(inv_d2);
      const double mono = cm[k] * inv_d;
      const double qdx = qxx[k] * dx + qxy[k] * dy + qxz[k] * dz;
      const double qdy = qxy[k] * dx + qyy[k] * dy + qyz[k] * dz;
      const double qdz = qxz[k] * dx + qyz[k] * dy + qzz[k] * dz;
      const double dqd = qdx * dx + qdy * dy + qdz * dz;
      const double inv_d5 = inv_d * inv_d2 * inv_d2;
      const double radial = -mono * inv_d2 - 2.5 * dqd * inv_d5 * inv_d2;
      ax += radial * dx + qdx * inv_d5;
      ay += radial * dy + qdy * inv_d5;
      az += radial * dz + qdz * inv_d5;
      phi += mono + 0.5 * dqd * inv_d5;
    }
  } else {
#pragma omp simd reduction(+ : ax, ay, az, phi)
    for (std::size_t k = 0; k < nn; ++k) {
      const double dx = xi - cx[k], dy = yi - cy[k], dz = zi - cz[k];
      const double inv_d2 = 1.0 / (dx * dx + dy * dy + dz * dz);
      const double inv_d = std::sqrt(inv_d2);
      const double mono = cm[k] * inv_d;
      const double radial = -mono * inv_d2;
      ax += radial * dx;
      ay += radial * dy;
      az += radial * dz;
      phi += mono;
    }
  }

  const std::size_t np = list.particle_count;
  const double* __restrict px = list.px.data();
  const double* __restrict py = list.py.data();
  const double* __restrict pz = list.pz.data();
  const double* __restrict pm = list.pm.data();
  const double* __restrict pr = list.pr.data();
  const std::uint32_t* __restrict index = list.index.data();
#pragma omp simd reduction(+ : ax, ay, az, phi)
  for (std::size_t k = 0; k < np; ++k) {
    const double dx = xi - px[k], dy = yi - py[k], dz = zi - pz[k];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double s = ri + pr[k];
    const double s2 = s * s;
    // One division per pair: the selected branch's denominator, 1/r^3 outside
    // contact, 1/s^5 inside (softened_kernel.hpp multiplied through by s^5).
    const bool touching = r2 < s2;
    const double q = 1.0 / (touching ? s2 * s2 * s : r2 * std::sqrt(r2));
    const double w = index[k] == i ? 0.0 : pm[k];  // a target does not pull itself
    const double force = touching ? (2.5 * s2 - 1.5 * r2) * q : q;
    const double pot = touching ? ((1.875 * s2 - 1.25 * r2) * s2 + 0.375 * r2 * r2) * q : r2 * q;
    ax -= w * force * dx;
    ay -= w * force * dy;
    az -= w * force * dz;
    phi += w * pot;
  }
  f.ax = ax;
  f.ay = ay;
  f.az = az;
  f.phi = phi;
  return f;
}

}  // namespace

// Cloned per instruction set: the list loops are the hot spot and gain about 2.5x
// from 512-bit vectors over the x86-64 baseline (bench_gravity); the loader picks
// the clone for the CPU at hand, so results are reproducible on one machine.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void fields_for_group(const InteractionList& list, const Octree& tree, std::uint32_t begin,
                      std::uint32_t end, bool quadrupole, FieldAtTarget* out) {
  for (std::uint32_t i = begin; i < end; ++i) out[i - begin] = field_at_target(list, tree, i, quadrupole);
}

}  // namespace tidalfrag::dem::detail
