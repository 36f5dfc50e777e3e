#pragma once
// Group tree walk (Barnes 1990, "A modified tree code"): targets are taken a group at
// a time (a small subtree, contiguous in Morton order). One walk per group collects
// the nodes every target of the group accepts and the particles of the leaves it
// must open; each target then sums the two lists in branch-free, vectorisable loops.
//
// A node is accepted for the group when |com - c_g| - R_g exceeds the node's accept
// distance (c_g, R_g: the targets' bounding sphere). Every target then satisfies the
// per-target criterion (octree.hpp) too, so the group walk is never less accurate than
// a per-target walk at the same theta, and softened pairs are never in a multipole.
#include <cstdint>
#include <vector>

#include "dem/engine/gravity/octree.hpp"

namespace tidalfrag::dem::detail {

struct InteractionList {
  // Accepted nodes [0, node_count): centre of mass, mass, traceless quadrupole.
  std::vector<double> cx, cy, cz, mass, qxx, qxy, qxz, qyy, qyz, qzz;
  // Particles of opened leaves [0, particle_count), with their sorted index so a
  // target can skip its own entry.
  std::vector<double> px, py, pz, pm, pr;
  std::vector<std::uint32_t> index;
  std::size_t node_count = 0;
  std::size_t particle_count = 0;

  // Capacity for at least `nodes` nodes and `particles` particles, keeping the content.
  void reserve(std::size_t nodes, std::size_t particles);
};

// Fills `list` for the targets [begin, end) of `tree` (sorted order).
void gather_interactions(const Octree& tree, std::uint32_t begin, std::uint32_t end,
                         InteractionList& list);

struct FieldAtTarget {
  double ax = 0.0, ay = 0.0, az = 0.0;  // acceleration / G
  double phi = 0.0;                     // potential / (-G)
};

// Fields at the sorted targets [begin, end) from their group's list, into out[0 ..
// end - begin); quadrupole terms only if asked.
void fields_for_group(const InteractionList& list, const Octree& tree, std::uint32_t begin,
                      std::uint32_t end, bool quadrupole, FieldAtTarget* out);

}  // namespace tidalfrag::dem::detail
