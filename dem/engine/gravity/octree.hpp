#pragma once
// Barnes-Hut octree over Morton-sorted particles (internal to dem/engine/gravity).
//
// Build, O(N log N) overall: Morton keys (O(N)), LSD radix sort (O(N)), then an
// iterative depth-first split of the sorted range by octant digit (each level costs
// O(N) binary-search work at most), then one reverse sweep for the moments.
// Nodes are stored contiguously in pre-order: an internal node's first child is the
// next node, and `next` jumps past the subtree, so walks need no stack.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/engine/gravity/gravity.hpp"

namespace tidalfrag::dem::detail {

struct OctreeNode {
  double com_x, com_y, com_z;  // centre of mass
  // Multipole accepted for a target at distance d > accept_distance from the centre of
  // mass: max(l/theta + delta, b_max + r_max,node + r_max,all), l the box side, delta
  // the offset of the centre of mass from the box centre, b_max bounding the members'
  // distance from the centre of mass. The second
  // term keeps every sphere that could touch the target out of the expansion (they
  // need the softened kernel) and the target out of its own node.
  double accept_distance;
  double mass;
  double q_xx, q_xy, q_xz, q_yy, q_yz, q_zz;  // traceless quadrupole sum m (3 x x^T - r^2 1)
  std::uint32_t next;   // index of the node after this subtree
  std::uint32_t begin;  // particle range [begin, end) in Morton order
  std::uint32_t end;
  std::uint32_t leaf;   // 1 for a leaf (interact with its particles), 0 otherwise
};

class Octree {
 public:
  // Sorts the particles and builds nodes and moments. Sources must be checked first.
  void build(const GravitySources& s, double opening_angle, std::size_t leaf_size,
             bool quadrupole);

  const std::vector<OctreeNode>& nodes() const { return nodes_; }
  std::size_t size() const { return x_.size(); }
  // Particle data in Morton order, and each sorted particle's input index.
  const double* x() const { return x_.data(); }
  const double* y() const { return y_.data(); }
  const double* z() const { return z_.data(); }
  const double* mass() const { return m_.data(); }
  const double* radius() const { return r_.data(); }
  const std::uint32_t* original_index() const { return order_.data(); }

 private:
  void sort_by_morton_key(const GravitySources& s);
  void split_nodes(std::size_t leaf_size);
  void compute_moments(double opening_angle, bool quadrupole);

  std::vector<std::uint64_t> keys_, keys_tmp_;
  std::vector<std::uint32_t> order_, order_tmp_;
  std::vector<double> x_, y_, z_, m_, r_;
  double origin_[3] = {0, 0, 0};
  double side_ = 1.0;
  double max_radius_ = 0.0;

  std::vector<OctreeNode> nodes_;
  // Per-node build scratch: box lower corner and side, parent, b_max, r_max.
  struct NodeBox { double lx, ly, lz, side; std::uint32_t parent; };
  std::vector<NodeBox> boxes_;
  std::vector<double> b_max_, r_max_;
  std::vector<std::uint32_t> subtree_size_;
};

}  // namespace tidalfrag::dem::detail
