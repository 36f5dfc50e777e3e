#include "dem/flyby/flyby_convergence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "core/number_format.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/log.hpp"

namespace tidalfrag::dem {

namespace {
bool same_mass(double a, double b, double relative_tolerance) {
  return relative_tolerance > 0.0 ? std::fabs(a - b) <= relative_tolerance * std::max(std::fabs(a), std::fabs(b))
                                  : a == b;
}
}  // namespace

std::string FragmentSignature::difference(const FragmentSignature& o, double ca_tolerance, double mass_tolerance,
                                          std::int64_t count_tolerance) const {
  if (std::llabs(count - o.count) > count_tolerance) return "count";
  if (!same_mass(largest_mass, o.largest_mass, mass_tolerance)) return "largest_mass";
  if (escaping != o.escaping) return "escaping";
  const bool nan_here = std::isnan(median_c_over_a), nan_there = std::isnan(o.median_c_over_a);
  const bool same_ca = (nan_here || nan_there) ? (nan_here && nan_there)
                                               : std::fabs(median_c_over_a - o.median_c_over_a) <= ca_tolerance;
  return same_ca ? "" : "median_c_over_a";
}

bool FragmentSignature::same_as(const FragmentSignature& o, double ca_tolerance, double mass_tolerance,
                                std::int64_t count_tolerance) const {
  return difference(o, ca_tolerance, mass_tolerance, count_tolerance).empty();
}

FragmentSignature fragment_signature(const FragmentCatalogue& cat, std::int64_t min_spheres, double minimum_mass) {
  FragmentSignature s;
  const std::size_t nf = cat.fragments.size();
  std::vector<std::int64_t> lowest(nf, std::numeric_limits<std::int64_t>::max());
  for (std::size_t i = 0; i < cat.particle_fragment.size(); ++i) {
    const auto f = static_cast<std::size_t>(cat.particle_fragment[i]);
    lowest[f] = std::min(lowest[f], static_cast<std::int64_t>(i));
  }
  std::vector<double> ca;
  for (std::size_t k = 0; k < nf; ++k) {
    const Fragment& f = cat.fragments[k];
    if (!is_fragment(static_cast<std::int64_t>(f.body.count), min_spheres) || f.body.mass < minimum_mass) continue;
    ++s.count;
    s.largest_mass = std::max(s.largest_mass, f.body.mass);
    ca.push_back(f.body.c / f.body.a);
    if (f.escaping) s.escaping.push_back(lowest[k]);
  }
  std::sort(s.escaping.begin(), s.escaping.end());
  if (ca.empty()) {
    s.median_c_over_a = std::numeric_limits<double>::quiet_NaN();
  } else {
    std::sort(ca.begin(), ca.end());
    const std::size_t m = ca.size() / 2;
    s.median_c_over_a = ca.size() % 2 ? ca[m] : 0.5 * (ca[m - 1] + ca[m]);
  }
  return s;
}

ConvergenceOptions read_convergence_options(ConfigNode node) {
  ConvergenceOptions o;
  o.window = node.quantity("window", dim::time, o.window, Range::positive());
  o.max_time = node.quantity("max_time", dim::time, o.max_time);
  o.check_interval = node.quantity("check_interval", dim::time, o.check_interval, Range::positive());
  o.after = node.quantity("after", dim::time, o.after);
  o.ca_tolerance = node.quantity("c_over_a_tolerance", dim::dimensionless, o.ca_tolerance, Range::closed(0.0, 1.0));
  o.minimum_mass = node.quantity("minimum_mass", dim::mass, o.minimum_mass, Range::nonnegative());
  o.mass_tolerance = node.quantity("mass_tolerance", dim::dimensionless, o.mass_tolerance, Range::closed(0.0, 1.0));
  o.count_tolerance = node.integer("count_tolerance", o.count_tolerance, 0, 1000000);
  if (!(o.max_time > o.after)) node.fail("max_time", "must be later than 'after' (" + readable_number(o.after) + " s)");
  if (o.check_interval > o.window)
    node.fail("check_interval", "must not exceed the window (" + readable_number(o.window) + " s)");
  return o;
}

bool ConvergenceTracker::check(double t, const FragmentSignature& s) {
  ++checks_;
  if (t < options_.after) return false;
  if (!has_last_ || !s.same_as(last_, options_.ca_tolerance, options_.mass_tolerance, options_.count_tolerance)) {
    if (has_last_)
      log::debug("flyby convergence: t = " + readable_number(t) + " s: " +
                 s.difference(last_, options_.ca_tolerance, options_.mass_tolerance, options_.count_tolerance) +
                 " changed (" + std::to_string(last_.count) + " -> " + std::to_string(s.count) + " fragments, median c/a " +
                 readable_number(last_.median_c_over_a) + " -> " + readable_number(s.median_c_over_a) + ")");
    last_ = s;
    has_last_ = true;
    last_change_ = t;
    return false;
  }
  return t - last_change_ >= options_.window;
}

std::string convergence_progress(const ConvergenceTracker& tracker, double t) {
  const ConvergenceOptions& o = tracker.options();
  const auto hours = [](double s) { return printf_number(s / constants::hour, "%.1f"); };
  const auto signed_hours = [](double s) { return printf_number(s / constants::hour, "%+.1f"); };
  if (!tracker.has_table()) return "table: compared from " + signed_hours(std::max(o.after, tracker.next_check())) + " h";
  const std::int64_t n = tracker.table().count;
  const double earliest = std::min(tracker.last_change() + o.window, o.max_time);
  return "table: " + std::to_string(n) + (n == 1 ? " fragment" : " fragments") + ", unchanged for " +
         hours(std::max(0.0, t - tracker.last_change())) + " of " + hours(o.window) + " h (ends at " +
         signed_hours(earliest) + " h at the earliest)";
}

std::vector<double> ConvergenceTracker::state() const {
  std::vector<double> v = {next_check_,
                           last_change_,
                           has_last_ ? 1.0 : 0.0,
                           static_cast<double>(checks_),
                           static_cast<double>(last_.count),
                           last_.largest_mass,
                           last_.median_c_over_a};
  for (auto e : last_.escaping) v.push_back(static_cast<double>(e));
  return v;
}

void ConvergenceTracker::restore(const std::vector<double>& v) {
  if (v.size() < 7) throw std::runtime_error("flyby: convergence state in the checkpoint is too short");
  next_check_ = v[0];
  last_change_ = v[1];
  has_last_ = v[2] != 0.0;
  checks_ = static_cast<std::size_t>(v[3]);
  last_.count = static_cast<std::int64_t>(v[4]);
  last_.largest_mass = v[5];
  last_.median_c_over_a = v[6];
  last_.escaping.clear();
  for (std::size_t k = 7; k < v.size(); ++k) last_.escaping.push_back(static_cast<std::int64_t>(v[k]));
}

}  // namespace tidalfrag::dem
