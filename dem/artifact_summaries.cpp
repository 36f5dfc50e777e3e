#include "dem/artifact_summaries.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/constants.hpp"
#include "core/log.hpp"
#include "core/number_format.hpp"
#include "dem/schema/aggregate_artifact.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

namespace d = dem_artifact;

std::string aggregate_summary(const ArtifactReader& r) {
  if (!r.has(aggregate_artifact::radius.name)) return "";
  const auto shape = r.shape(aggregate_artifact::radius.name);  // a crafted scalar has none
  return shape.size() == 1 ? "aggregate of " + std::to_string(shape[0]) + " particles\n" : "";
}

namespace {

// How the flyby ended and what it cost (dem.h5 root attributes; absent from a
// `tidalfrag fragments` table): "run: ended at t = +5.0 h (converged: the fragment
// table unchanged since +0.83 h); 1640000 steps of 0.0178 s in 1h45m over 2 segments".
std::string run_line(const ArtifactReader& r) {
  if (!r.has_attribute("/", dem_artifact::attr::stop_reason.name) ||
      !r.has_attribute("/", dem_artifact::attr::end_time.name))
    return "";
  const auto hours = [](double s) { return printf_number(s / constants::hour, "%+.3g") + " h"; };
  const std::string reason = r.attribute("/", dem_artifact::attr::stop_reason.name);
  std::string line =
      "run: ended at t = " + hours(r.attribute_double("/", dem_artifact::attr::end_time.name)) + " (" + reason;
  if (reason == "converged" && r.has_attribute("/", dem_artifact::attr::convergence_last_change.name))
    line += ": the fragment table unchanged since " +
            hours(r.attribute_double("/", dem_artifact::attr::convergence_last_change.name));
  else if (reason == "cap")
    line += ": the convergence cap, the table still changing";
  line += ")";
  if (r.has_attribute("/", dem_artifact::attr::steps.name) && r.has_attribute("/", dem_artifact::attr::time_step.name))
    line += "; " + printf_number(r.attribute_double("/", dem_artifact::attr::steps.name), "%.0f") + " steps of " +
            printf_number(r.attribute_double("/", dem_artifact::attr::time_step.name), "%.3g") + " s";
  if (r.has_attribute("/", dem_artifact::attr::wall_time.name)) {
    line += " in " + format_duration(r.attribute_double("/", dem_artifact::attr::wall_time.name));
    if (r.has_attribute("/", dem_artifact::attr::segments.name)) {
      const double segments = r.attribute_double("/", dem_artifact::attr::segments.name);
      if (segments > 1.0) line += " over " + printf_number(segments, "%.0f") + " segments";
    } else if (r.has_attribute("/", dem_artifact::attr::resumed.name) &&
               r.attribute_double("/", dem_artifact::attr::resumed.name) > 0.5) {
      line += " (its last segment: this file predates the whole run's wall time)";
    }
  }
  return line + "\n";
}

}  // namespace

std::string dem_summary(const ArtifactReader& r) {
  std::ostringstream out;
  const auto mass = read_if_present(r, d::mass);
  const auto ca = read_if_present(r, d::c_over_a);
  const auto esc = read_if_present(r, d::escaping);
  const auto period = read_if_present(r, d::effective_spin_period);
  const std::int64_t min_spheres = d::fragment_min_spheres(r);
  std::vector<char> is_frag(mass.size(), 1);
  if (r.has(d::count.name)) is_frag = d::fragment_rows(d::read_fragment_table(r, 0u));
  double total = 0;
  for (double m : mass) total += m;
  std::size_t counted = 0, below = 0, big = 0, escaping = 0, elongated = 0;
  double ca_min = 1, ca_max = 0;
  for (std::size_t i = 0; i < mass.size(); ++i) {
    if (i < is_frag.size() && !is_frag[i]) {
      ++below;
      continue;
    }
    ++counted;
    if (mass[i] < 1e6) continue;
    ++big;
    if (i < esc.size() && esc[i] > 0.5) ++escaping;
    if (i < ca.size()) {
      ca_min = std::min(ca_min, ca[i]);
      ca_max = std::max(ca_max, ca[i]);
      if (ca[i] < 0.3) ++elongated;
    }
  }
  out << "fragments (>= " << min_spheres << " spheres): " << counted << ", " << big << " with mass >= 1e6 kg";
  if (big)
    out << " (" << escaping << " escaping, " << elongated << " with c/a < 0.3, c/a " << printf_number(ca_min, "%.2f")
        << " .. " << printf_number(ca_max, "%.2f") << ")";
  out << "; " << below << " smaller groups in dem.h5\n";
  if (!mass.empty() && total > 0)
    out << "largest fragment: " << printf_number(100 * mass[0] / total, "%.1f") << "% of the mass";
  if (!period.empty() && std::isfinite(period[0]))
    out << ", spin period " << printf_number(period[0] / constants::hour, "%.1f") << " h";
  out << "\n";
  out << run_line(r);
  return out.str();
}

std::vector<Headline> aggregate_headlines(const ArtifactReader& r) {
  std::vector<Headline> out;
  const auto shape = r.has(aggregate_artifact::radius.name) ? r.shape(aggregate_artifact::radius.name)
                                                            : std::vector<std::size_t>{};
  out.push_back({"particles", shape.size() == 1 ? static_cast<double>(shape[0]) : std::nan(""), "1",
                 "spheres in the pile"});
  out.push_back({"settled",
                 r.has_attribute("/", aggregate_artifact::attr::settled.name)
                     ? r.attribute_double("/", aggregate_artifact::attr::settled.name)
                     : std::nan(""),
                 "1", "1 if the pile came to rest within the time limit"});
  return out;
}

std::vector<Headline> dem_headlines(const ArtifactReader& r) {
  const auto mass = read_if_present(r, d::mass);
  const auto ca = read_if_present(r, d::c_over_a);
  const auto esc = read_if_present(r, d::escaping);
  const auto f_e = read_if_present(r, d::energy_change_fraction);
  std::vector<char> is_frag(mass.size(), 1);
  if (r.has(d::count.name)) is_frag = d::fragment_rows(d::read_fragment_table(r, 0u));
  const double nan = std::nan("");
  double total = 0, escaping_mass = 0, largest = 0, ca_min = nan, fe_max = nan;
  std::size_t fragments = 0, big = 0, big_escaping = 0;
  for (std::size_t i = 0; i < mass.size(); ++i) {
    total += mass[i];
    if (i < is_frag.size() && !is_frag[i]) continue;
    ++fragments;
    largest = std::max(largest, mass[i]);
    const bool escapes = i < esc.size() && esc[i] > 0.5;
    if (escapes) escaping_mass += mass[i];
    if (i < f_e.size() && std::isfinite(f_e[i]) && !(fe_max >= f_e[i])) fe_max = f_e[i];
    if (mass[i] < 1e6) continue;
    ++big;
    if (escapes) ++big_escaping;
    if (i < ca.size() && !(ca_min <= ca[i])) ca_min = ca[i];
  }
  const auto fraction = [&](double m) { return total > 0 ? m / total : nan; };
  std::vector<Headline> out = {
      {"fragments", static_cast<double>(fragments), "1", "fragments by the fragment rule (flyby.fragments.min_spheres)"},
      {"fragments_1e6kg", static_cast<double>(big), "1", "fragments of at least 1e6 kg"},
      {"escaping_1e6kg", static_cast<double>(big_escaping), "1", "fragments of at least 1e6 kg that escape the star"},
      {"escaping_mass_fraction", fraction(escaping_mass), "1", "mass of the escaping fragments over the whole mass"},
      {"largest_mass_fraction", fraction(largest), "1", "the largest fragment's mass over the whole mass"},
      {"min_c_over_a", ca_min, "1", "the smallest c/a of the fragments of at least 1e6 kg"},
      {"max_energy_change_fraction", fe_max, "1", "the largest f_E = (E' - E_0)/|E_0| of the fragments"},
  };
  if (r.has_attribute("/", dem_artifact::attr::end_time.name))
    out.push_back({"end_time", r.attribute_double("/", dem_artifact::attr::end_time.name), "s",
                   "when the flyby ended, since periastron"});
  return out;
}

std::string fragment_table_text(const ArtifactReader& reader) {
  const d::FragmentTable t = d::read_fragment_table(
      reader, d::shape_columns | d::motion_columns);
  const std::vector<char> keep = d::fragment_rows(t);
  std::string text = "# row  spheres  mass_kg  a_m  b_m  c_m  b/a  c/a  escaping  v_infinity_m/s  spin_period_h\n";
  char line[512];
  std::size_t left_out = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (!keep[i]) {
      ++left_out;
      continue;
    }
    std::snprintf(line, sizeof line, "%zu  %lld  %.4g  %.4g  %.4g  %.4g  %.3f  %.3f  %s  %.4g  %.4g\n", i,
                  static_cast<long long>(t.count[i]), t.mass[i], t.a[i], t.b[i], t.c[i], t.b[i] / t.a[i],
                  t.c[i] / t.a[i], t.escaping[i] ? "yes" : "no", t.v_infinity[i], t.effective_spin_period[i] / constants::hour);
    text += line;
  }
  text += "# " + std::to_string(t.rows() - left_out) + " fragments (>= " + std::to_string(t.min_spheres) +
          " spheres); " + std::to_string(left_out) + " smaller bodies left out\n";
  return text;
}

std::string fragments_summary(const ArtifactReader& r) {
  return "fragments of " + r.attribute("/", dem_artifact::attr::source.name) + " at t = " +
         printf_number(r.attribute_double("/", dem_artifact::attr::state_time.name) / constants::hour, "%.4g") +
         " h since periastron\n" + dem_summary(r);
}

// A flyby snapshot: the time and the touching groups.
std::string snapshot_summary(const ArtifactReader& r) {
  if (!r.has(d::snapshot_group.name) || !r.has_attribute("/", dem_artifact::attr::state_time.name)) return "";
  const auto group = r.read_ints(d::snapshot_group.name);
  const auto mass = read_if_present(r, d::particle_mass);
  std::vector<double> group_mass;
  std::vector<std::size_t> group_count;
  double total = 0;
  for (std::size_t i = 0; i < group.size(); ++i) {
    if (group[i] < 0) continue;
    const auto g = static_cast<std::size_t>(group[i]);
    if (g >= group_mass.size()) group_mass.resize(g + 1, 0.0), group_count.resize(g + 1, 0);
    const double m = i < mass.size() ? mass[i] : 1.0;
    group_mass[g] += m;
    ++group_count[g];
    total += m;
  }
  std::size_t largest = 0, multi = 0;
  for (std::size_t g = 0; g < group_mass.size(); ++g) {
    if (group_mass[g] > group_mass[largest]) largest = g;
    if (group_count[g] >= 2) ++multi;
  }
  std::ostringstream out;
  out << "snapshot at t = "
      << printf_number(r.attribute_double("/", dem_artifact::attr::state_time.name) / constants::hour, "%.4g")
      << " h since periastron: " << group.size() << " spheres in " << group_mass.size() << " touching groups (" << multi
      << " of >= 2 spheres)";
  if (!group_mass.empty() && total > 0)
    out << "; largest group " << group_count[largest] << " spheres, "
        << printf_number(100 * group_mass[largest] / total, "%.1f") << "% of the mass";
  out << "\n";
  return out.str();
}

}  // namespace tidalfrag::dem
