#pragma once
// Soft-sphere contacts (Schwartz et al. 2012; Zhang et al. 2017; docs/scene_dem.md): per
// pair the normal law (linear spring-dashpot or Hertz, always on), tangential spring with
// Coulomb cap (friction), rolling and twisting springs with caps (rolling, twisting) and
// the cohesive pull (cohesion), each a piece of dem/engine/contact/ listed in
// dem/engine/contact/pieces.hpp. The pieces are composed at compile time: one kernel
// instance per normal law and set of optional pieces, so a piece that is off costs
// nothing in the hot loop.
//
// Contact history (tangential spring, rolling angle, twisting angle: the columns the
// pieces declare) lives in slots parallel to the Verlet pair list, is carried across
// rebuilds by a merge of the two sorted lists, is cleared when a pair separates, and is
// rotated with the contact frame (projected onto the current tangent plane at unchanged
// length) every step.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/engine/contact/pieces.hpp"
#include "dem/engine/material.hpp"
#include "dem/engine/neighbour_list.hpp"
#include "dem/engine/particles.hpp"

namespace tidalfrag::dem {

// The history columns of every piece, laid end to end in registry order
// (contact::Registry::history_offset), one value per pair in each. sx .. twist name the
// built-in pieces' columns.
struct ContactHistory {
  static constexpr int width = contact::Registry::history_width;
  std::array<std::vector<double>, width> column;

  std::vector<double>& sx = column[offset_of<contact::TangentialSpring>()];  // tangential spring displacement (m)
  std::vector<double>& sy = column[offset_of<contact::TangentialSpring>() + 1];
  std::vector<double>& sz = column[offset_of<contact::TangentialSpring>() + 2];
  std::vector<double>& rx = column[offset_of<contact::RollingSpring>()];  // rolling angle (rad, in the tangent plane)
  std::vector<double>& ry = column[offset_of<contact::RollingSpring>() + 1];
  std::vector<double>& rz = column[offset_of<contact::RollingSpring>() + 2];
  std::vector<double>& twist = column[offset_of<contact::TwistingSpring>()];  // twisting angle (rad)

  ContactHistory() = default;
  ContactHistory(const ContactHistory& o) : column(o.column) {}
  ContactHistory(ContactHistory&& o) noexcept : column(std::move(o.column)) {}
  ContactHistory& operator=(const ContactHistory& o) {
    column = o.column;
    return *this;
  }
  ContactHistory& operator=(ContactHistory&& o) noexcept {
    column = std::move(o.column);
    return *this;
  }
  void resize(std::size_t n);
  std::size_t size() const { return column[0].size(); }
  // True when pair k holds a history (some column not at rest).
  bool held(std::size_t k) const;

 private:
  template <class Piece>
  static constexpr std::size_t offset_of() {
    return static_cast<std::size_t>(contact::Registry::history_offset(contact::Registry::index_of<Piece>()));
  }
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
  // The normal law material.input.normal_law with the optional pieces whose effects are
  // listed (friction, rolling, twisting, cohesion; others are ignored).
  ContactEngine(const ResolvedMaterial& material, const DemEffects& effects, double skin,
                int threads);

  void set_cohesion(double c_p);
  // The thread count from the next call on (>= 1; Simulation::set_threads).
  void set_threads(int threads);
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
  // Overlaps and stored spring energies at the current positions and history. With
  // `ids` (ids[slot]: the caller index) the sums run in the order of the pairs' ids, so
  // they are the same bit for bit whatever the slot order and the list's build time.
  ContactSummary summary(const ParticleArrays& p, const std::uint32_t* ids = nullptr) const;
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

  // Every piece of the registry, resolved from the material (the kernel uses those on).
  using Model = contact::Registry::Model;

  // Per-pair constants of the pieces (registry order, contact::Registry::constant_offset)
  // and the reduced radius, resolved at each neighbour rebuild (structure of arrays,
  // parallel to the pair list; empty when unused).
  struct PairConstants {
    std::array<std::vector<double>, contact::Registry::constant_width> column;
    std::vector<double> reduced_radius;
  };

  // Accelerations of the previous step and the half step h they predict over.
  struct Predictor {
    const double *ax, *ay, *az, *alx, *aly, *alz;
    double h;
  };
  // One kernel instance (normal law, optional pieces) over the pairs [begin, end).
  using Kernel = double (*)(const Model&, const PairConstants&, const ParticleArrays&, const NeighbourList&,
                          ContactHistory&, std::uint8_t* touched, double dt, const Predictor&,
                          double* buffer, std::size_t begin, std::size_t end);

 private:
  void resolve_pair_constants(const ParticleArrays& p);
  void select_kernel();
  bool active(std::size_t piece) const { return contact::Registry::active(piece, law_, mask_); }
  Model model_{};
  PairConstants pair_constants_;
  std::size_t law_ = 0;  // the normal law's registry index
  unsigned mask_ = 0;    // bit b: optional piece b on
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
