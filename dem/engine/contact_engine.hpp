#pragma once
// Soft-sphere contacts (Schwartz et al. 2012; Zhang et al. 2017; docs/scene_dem.md): per
// pair the normal spring-dashpot (always), tangential spring with Coulomb cap
// (friction), rolling and twisting springs with caps (rolling, twisting) and the
// cohesive pull (cohesion), each a piece of dem/engine/contact/ sharing one damping law
// (dem/engine/contact/damping.hpp). The pieces are composed once, at set-up, as one template
// instance, so an effect that is off costs nothing in the hot loop.
//
// Contact history (tangential spring, rolling angle, twisting angle) lives in slots
// parallel to the Verlet pair list, is carried across rebuilds by a merge of the two
// sorted lists, is cleared when a pair separates, and is rotated with the contact
// frame (projected onto the current tangent plane at unchanged length) every step.
#include <cstdint>
#include <vector>

#include "dem/engine/contact/cohesion.hpp"
#include "dem/engine/contact/normal.hpp"
#include "dem/engine/contact/rolling.hpp"
#include "dem/engine/contact/tangential.hpp"
#include "dem/engine/contact/twisting.hpp"
#include "dem/engine/material.hpp"
#include "dem/engine/neighbour_list.hpp"
#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

struct ContactComponents {
  bool friction = false;
  bool rolling = false;
  bool twisting = false;
  bool cohesion = false;
};

struct ContactHistory {
  std::vector<double> sx, sy, sz;  // tangential spring displacement (m)
  std::vector<double> rx, ry, rz;  // accumulated rolling angle (rad, vector in the tangent plane)
  std::vector<double> twist;       // accumulated twisting angle (rad)
  void resize(std::size_t n);
};

// Pairs of a contact list as caller ids (first < second), with their histories.
struct ContactState {
  std::vector<std::uint32_t> first, second;
  ContactHistory history;
};

struct ContactSummary {
  std::size_t contacts = 0;
  double max_overlap_fraction = 0.0;  // overlap / smaller radius
  double sum_overlap_fraction = 0.0;
  std::uint32_t max_i = 0, max_j = 0;  // slots
  double spring_energy = 0.0;
  double cohesion_energy = 0.0;
};

class ContactEngine {
 public:
  ContactEngine(const ResolvedMaterial& material, ContactComponents components, double skin,
                int threads);

  void set_cohesion(double c_p);
  const ContactComponents& components() const { return components_; }
  // True when some particle moved more than half the skin since the last rebuild.
  bool needs_rebuild(const ParticleArrays& p) const { return list_.needs_rebuild(p, threads_); }
  // Rebuilds the neighbour list over the slots of `p` (ids[slot]: the particle's
  // caller index) with every history at rest; carry history over with restore_history.
  void rebuild(const ParticleArrays& p, const std::vector<std::uint32_t>& ids);
  // Overwrites a (m/s^2) and alpha (rad/s^2) with the contact accelerations, advancing
  // the spring histories by dt with the current (half-step) velocities; on entry a and
  // alpha hold the previous accelerations, which predict the end-of-step velocities
  // for the dashpots. Returns the largest
  // overlap fraction seen (for the abort check).
  double compute(const ParticleArrays& p, double dt, double* ax, double* ay, double* az,
                 double* alx, double* aly, double* alz);
  // Overlaps and stored spring energies at the current positions and history.
  ContactSummary summary(const ParticleArrays& p) const;
  // Slots of the pairs whose spheres overlap now.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> touching_pairs(const ParticleArrays& p) const;

  // The list's pairs that hold a history (a spring not at rest), as caller ids
  // (first < second) with their histories; sorted by (first, second) when asked
  // (checkpoints), else in list order.
  ContactState state(const std::vector<std::uint32_t>& ids, bool sorted) const;
  // Copies the history of the pairs of `s` (caller ids, first < second, any order) onto
  // the matching pairs of the current list; pairs it does not hold keep theirs.
  void restore_history(const ContactState& s, const std::vector<std::uint32_t>& ids);
  const NeighbourList& neighbours() const { return list_; }
  const ContactHistory& history() const { return history_; }
  std::uint64_t rebuilds() const { return rebuilds_; }

  // The contact pieces (dem/engine/contact/), resolved from the material.
  struct Model {
    contact::NormalSpring normal;
    contact::TangentialSpring tangential;
    contact::RollingSpring rolling;
    contact::TwistingSpring twisting;
    contact::Cohesion cohesion;
  };

  // Per-pair dashpot coefficients and reduced radius, resolved at each neighbour
  // rebuild (structure of arrays, parallel to the pair list; empty when unused).
  struct PairConstants {
    std::vector<double> normal_dashpot, tangential_dashpot, rolling_dashpot, twisting_dashpot, reduced_radius;
  };

  // Accelerations of the previous step and the half step h they predict over.
  struct Predictor {
    const double *ax, *ay, *az, *alx, *aly, *alz;
    double h;
  };

 private:
  void resolve_pair_constants(const ParticleArrays& p);
  using Kernel = double (*)(const Model&, const PairConstants&, const ParticleArrays&, const NeighbourList&,
                          ContactHistory&, std::uint8_t* touched, double dt, const Predictor&,
                          double* buffer, std::size_t begin, std::size_t end);
  Model model_{};
  PairConstants pair_constants_;
  ContactComponents components_;
  Kernel kernel_ = nullptr;
  double skin_;
  int threads_;
  NeighbourList list_;
  ContactHistory history_;
  std::vector<double> buffer_;  // 9 per pair: force on first, torque on first, torque on second
  // Per pair: 1 when it touched at the last step (its buffer entry and history may be
  // non-zero), 0 when both are known zero; a pair that stays apart then costs no stores.
  std::vector<std::uint8_t> touched_;
  std::uint64_t rebuilds_ = 0;
};

}  // namespace tidalfrag::dem
