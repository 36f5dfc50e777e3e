#include "dem/artifact_summaries.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/number_format.hpp"
#include "dem/schema/aggregate_artifact.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

namespace d = dem_artifact;

std::string aggregate_summary(const ArtifactReader& r) {
  if (!r.has(aggregate_artifact::radius.name)) return "";
  return "aggregate of " + std::to_string(r.shape(aggregate_artifact::radius.name)[0]) + " particles\n";
}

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
    out << ", spin period " << printf_number(period[0] / 3600, "%.1f") << " h";
  out << "\n";
  return out.str();
}

std::string fragments_summary(const ArtifactReader& r) {
  return "fragments of " + r.attribute("/", "source") + " at t = " +
         printf_number(r.attribute_double("/", "time") / 3600.0, "%.4g") + " h since periastron\n" + dem_summary(r);
}

// A flyby snapshot: the time and the touching groups.
std::string snapshot_summary(const ArtifactReader& r) {
  if (!r.has(d::snapshot_group.name) || !r.has_attribute("/", "time")) return "";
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
  out << "snapshot at t = " << printf_number(r.attribute_double("/", "time") / 3600.0, "%.4g")
      << " h since periastron: " << group.size() << " spheres in " << group_mass.size() << " touching groups ("
      << multi << " of >= 2 spheres)";
  if (!group_mass.empty() && total > 0)
    out << "; largest group " << group_count[largest] << " spheres, "
        << printf_number(100 * group_mass[largest] / total, "%.1f") << "% of the mass";
  out << "\n";
  return out.str();
}

}  // namespace tidalfrag::dem
