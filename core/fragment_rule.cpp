#include "core/fragment_rule.hpp"

#include <cmath>

namespace tidalfrag {

std::int64_t fragment_min_spheres(const ArtifactReader& dem) {
  if (!dem.has_attribute("/", kFragmentMinSpheresAttribute)) return kDefaultFragmentMinSpheres;
  const double v = dem.attribute_double("/", kFragmentMinSpheresAttribute);
  if (!(v >= 1.0) || v != std::floor(v))
    throw ArtifactError(dem.path().string() + ": attribute " + kFragmentMinSpheresAttribute +
                        " must be a whole number >= 1");
  return static_cast<std::int64_t>(v);
}

std::vector<char> fragment_rows(const ArtifactReader& dem) {
  const std::int64_t min_spheres = fragment_min_spheres(dem);
  const std::vector<std::int64_t> count = dem.read_ints("fragments/count");
  std::vector<char> keep(count.size());
  for (std::size_t i = 0; i < count.size(); ++i) keep[i] = is_fragment(count[i], min_spheres) ? 1 : 0;
  return keep;
}

FragmentSelection read_fragment_selection(ConfigNode& node, const FragmentSelection& defaults) {
  FragmentSelection s;
  s.escaping_only = node.boolean("escaping_only", defaults.escaping_only);
  s.minimum_mass = node.quantity("minimum_mass", dim::mass, defaults.minimum_mass, Range::nonnegative());
  // "No limit" is the default for stages that take every selected fragment; then the
  // key is known (for "did you mean") but nothing enters the resolved scene.
  node.mark_used("max_count");
  if (node.has("max_count") || defaults.max_count != std::numeric_limits<std::int64_t>::max())
    s.max_count = node.integer("max_count", defaults.max_count, 1, std::numeric_limits<std::int64_t>::max());
  return s;
}

std::vector<std::size_t> select_fragment_rows(const ArtifactReader& dem, const FragmentSelection& selection,
                                              const std::function<bool(std::size_t)>& also) {
  const std::vector<char> is_fragment_row = fragment_rows(dem);
  const std::vector<double> mass = dem.read_doubles("fragments/mass");
  const std::vector<std::int64_t> escaping = dem.read_ints("fragments/escaping");
  if (mass.size() != is_fragment_row.size() || escaping.size() != is_fragment_row.size())
    throw ArtifactError(dem.path().string() + ": fragments/mass, count and escaping differ in length");
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < mass.size() && static_cast<std::int64_t>(rows.size()) < selection.max_count; ++i) {
    if (!is_fragment_row[i] || mass[i] < selection.minimum_mass) continue;
    if (selection.escaping_only && escaping[i] == 0) continue;
    if (also && !also(i)) continue;
    rows.push_back(i);
  }
  return rows;
}

}  // namespace tidalfrag
