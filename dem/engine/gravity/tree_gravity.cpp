// Barnes-Hut tree gravity. The octree (octree.hpp) is rebuilt on every call; targets
// are processed a group at a time (interaction_list.hpp): one walk per group of at
// most group_size Morton-contiguous targets, then per-target sums over the group's
// lists. OpenMP over groups; every target's sum has a fixed order and each target is
// written by exactly one thread, so results do not depend on the thread count.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "dem/engine/gravity/gravity.hpp"
#include "dem/engine/gravity/interaction_list.hpp"
#include "dem/engine/gravity/octree.hpp"
#include "dem/engine/gravity/source_checks.hpp"

namespace tidalfrag::dem {
namespace {

// Largest target group. Larger groups walk less but accept fewer nodes; at N = 2e4,
// theta = 0.5 the cost is flat (within 10%) for groups of 16 .. 64 and leaves of 8 .. 16.
constexpr std::uint32_t group_size = 32;

class TreeGravity final : public GravitySolver {
 public:
  explicit TreeGravity(const GravityOptions& options) : options_(options) {
    detail::check_gravity_options(options_, "tree");
  }

  void accelerations(const GravitySources& s, double* ax, double* ay, double* az) override {
    build(s);
    const std::uint32_t* original = tree_.original_index();
    const double G = options_.G;
    for_each_target([&](std::uint32_t i, const detail::FieldAtTarget& f) {
      const std::uint32_t out = original[i];
      ax[out] = G * f.ax;
      ay[out] = G * f.ay;
      az[out] = G * f.az;
    });
  }

  double potential_energy(const GravitySources& s) override {
    build(s);
    phi_.assign(tree_.size(), 0.0);
    for_each_target([&](std::uint32_t i, const detail::FieldAtTarget& f) { phi_[i] = f.phi; });
    // Serial sum in Morton order: independent of the thread split.
    double u = 0.0;
    const double* m = tree_.mass();
    for (std::size_t i = 0; i < phi_.size(); ++i) u += m[i] * phi_[i];
    return -0.5 * options_.G * u;
  }

  std::string name() const override { return "tree"; }
  void set_threads(int threads) override { options_.threads = std::max(0, threads); }

 private:
  void build(const GravitySources& s) {
    detail::check_gravity_sources(s, "tree");
    tree_.build(s, options_.opening_angle, options_.leaf_size, options_.quadrupole);
    // Groups: the largest subtrees holding at most group_size particles (their
    // targets are compact, so the group's bounding sphere stays small).
    groups_.clear();
    const auto& nodes = tree_.nodes();
    std::uint32_t k = 0;
    while (k < nodes.size()) {
      const detail::OctreeNode& nd = nodes[k];
      if (nd.leaf || nd.end - nd.begin <= group_size) {
        groups_.push_back(k);
        k = nd.next;
      } else {
        ++k;
      }
    }
  }

  template <typename Store>
  void for_each_target(Store store) {
    const long group_count = static_cast<long>(groups_.size());
    const auto& nodes = tree_.nodes();
    const bool quadrupole = options_.quadrupole;
#pragma omp parallel num_threads(detail::gravity_threads(options_))
    {
      detail::InteractionList list;
      std::vector<detail::FieldAtTarget> fields;
#pragma omp for schedule(dynamic, 1)
      for (long g = 0; g < group_count; ++g) {
        const detail::OctreeNode& group = nodes[groups_[g]];
        fields.resize(group.end - group.begin);
        detail::gather_interactions(tree_, group.begin, group.end, list);
        detail::fields_for_group(list, tree_, group.begin, group.end, quadrupole, fields.data());
        for (std::uint32_t i = group.begin; i < group.end; ++i) store(i, fields[i - group.begin]);
      }
    }
  }

  GravityOptions options_;
  detail::Octree tree_;
  std::vector<std::uint32_t> groups_;  // node index of each target group
  std::vector<double> phi_;
};

}  // namespace

std::unique_ptr<GravitySolver> make_tree_gravity(const GravityOptions& options) {
  return std::make_unique<TreeGravity>(options);
}

}  // namespace tidalfrag::dem
