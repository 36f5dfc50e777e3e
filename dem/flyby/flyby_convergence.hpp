#pragma once
// `end_time: converged` of the flyby (docs/scene_flyby.md): the run stops once the
// fragment table has not changed over a window after the last separation, or at a cap.
//
// The table is summarised by a signature: the number of fragments (groups of at least
// flyby.fragments.min_spheres spheres, core/fragment_rule.hpp, and of at least
// convergence.minimum_mass), the largest fragment's mass, the median c/a over those
// fragments, and the escaping set (each escaping fragment named by its lowest particle
// index). The signature is compared at every check; a change (a separation, a merger,
// an escape gained or lost, the count or the largest mass moving by more than their
// tolerances, c/a by more than an absolute one) restarts the window. Each check is
// compared with the signature of the last change, so tolerated drifts do not add up. With the defaults (no minimum
// mass, exact largest mass) one sphere landing on the largest fragment is a change; the
// Figure 1/2 scenes compare the paper's table (>= 1e6 kg, largest mass to 1%, the count
// to one fragment: a pair near 1e6 kg gaining or losing a sphere) instead. Checks before `after` (periastron by default)
// do not count: the pile cannot have separated before the tide's peak.
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "dem/flyby/fragments.hpp"

namespace tidalfrag::dem {

struct FragmentSignature {
  std::int64_t count = 0;
  double largest_mass = 0.0;
  double median_c_over_a = 0.0;       // NaN with no fragment
  std::vector<std::int64_t> escaping;  // lowest particle index of each escaping fragment, sorted
  // The same escaping set, count within `count_tolerance` fragments, largest mass within
  // `mass_tolerance` (relative), median c/a within `ca_tolerance` (absolute).
  bool same_as(const FragmentSignature& other, double ca_tolerance, double mass_tolerance = 0.0,
               std::int64_t count_tolerance = 0) const;
  // What differs from `other` ("count", "largest_mass", "escaping", "median_c_over_a"),
  // empty when same_as.
  std::string difference(const FragmentSignature& other, double ca_tolerance, double mass_tolerance = 0.0,
                         std::int64_t count_tolerance = 0) const;
};

// The signature over fragments of >= min_spheres spheres and >= minimum_mass kg.
FragmentSignature fragment_signature(const FragmentCatalogue& catalogue, std::int64_t min_spheres,
                                     double minimum_mass = 0.0);

struct ConvergenceOptions {
  double window = 4.0 * constants::hour;   // s the table must stay unchanged
  double max_time = 2.0 * constants::day;  // s since periastron: the cap
  double check_interval = 600.0;           // s simulated between checks
  double after = 0.0;                      // s since periastron before which checks do not count
  double ca_tolerance = 0.01;              // of the median c/a
  double minimum_mass = 0.0;               // kg: fragments lighter than this are not compared
  double mass_tolerance = 0.0;             // relative, of the largest fragment's mass
  std::int64_t count_tolerance = 0;  // fragments the count may differ by
};

// Reads flyby.convergence (only read with end_time: converged).
ConvergenceOptions read_convergence_options(ConfigNode node);

class ConvergenceTracker {
 public:
  explicit ConvergenceTracker(ConvergenceOptions options = {}) : options_(options) {}
  const ConvergenceOptions& options() const { return options_; }
  // Time of the next check (s since periastron).
  double next_check() const { return next_check_; }
  void set_next_check(double t) { next_check_ = t; }
  // Records the signature at time t; true once it has not changed for `window`.
  bool check(double t, const FragmentSignature& signature);
  double last_change() const { return last_change_; }
  std::size_t checks() const { return checks_; }
  // The table of the last change; false before the first check that counts.
  bool has_table() const { return has_last_; }
  const FragmentSignature& table() const { return last_; }

  // The tracker's state as numbers (kept in the flyby checkpoint so a resume is exact).
  std::vector<double> state() const;
  void restore(const std::vector<double>& state);

 private:
  ConvergenceOptions options_;
  double next_check_ = 0.0;
  double last_change_ = 0.0;
  bool has_last_ = false;
  std::size_t checks_ = 0;
  FragmentSignature last_;
};

// The run's convergence at time t (s since periastron) for its progress line, e.g.
// "table: 12 fragments, unchanged for 1.3 of 4.0 h (ends at +9.6 h at the earliest)", or
// "table: compared from +0.0 h" before the first check that counts.
std::string convergence_progress(const ConvergenceTracker& tracker, double t);

}  // namespace tidalfrag::dem
