#include "core/fragment_rule.hpp"

#include <cmath>
#include <stdexcept>

namespace tidalfrag {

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

std::vector<std::size_t> select_fragment_rows(const std::vector<std::int64_t>& count, const std::vector<double>& mass,
                                              const std::vector<std::int64_t>& escaping, std::int64_t min_spheres,
                                              const FragmentSelection& selection,
                                              const std::function<bool(std::size_t)>& also) {
  if (mass.size() != count.size() || escaping.size() != count.size())
    throw std::invalid_argument("select_fragment_rows: mass, count and escaping differ in length");
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < mass.size() && static_cast<std::int64_t>(rows.size()) < selection.max_count; ++i) {
    if (!is_fragment(count[i], min_spheres) || mass[i] < selection.minimum_mass) continue;
    if (selection.escaping_only && escaping[i] == 0) continue;
    if (also && !also(i)) continue;
    rows.push_back(i);
  }
  return rows;
}

}  // namespace tidalfrag
