#pragma once
// Which rows of dem.h5's fragment table count as fragments.
//
// The flyby writes every touching group to dem.h5, single spheres included (they are
// the debris the paper's Figure 1 shows as dots). The headline counts (the run
// summary, `tidalfrag info`, `tidalfrag report`, the plots) and the bodies handed to
// the thermal, drift and outgassing stages use one rule only: a fragment has at least
// `min_spheres` spheres. The scene sets it once, as flyby.fragments.min_spheres
// (docs/scene_flyby.md); the flyby records it in dem.h5 as the root attribute
// `fragment_min_spheres`, and every reader takes it from there through dem.h5's
// typed reader (dem/schema/dem_artifact.hpp), so no stage can apply a different rule.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "core/config.hpp"

namespace tidalfrag {

// Default of flyby.fragments.min_spheres, also used for a dem.h5 written before the
// attribute existed: a single sphere is not a fragment.
constexpr std::int64_t kDefaultFragmentMinSpheres = 2;

// Name of the dem.h5 root attribute that records the rule.
constexpr const char* kFragmentMinSpheresAttribute = "fragment_min_spheres";

// The rule itself.
inline bool is_fragment(std::int64_t sphere_count, std::int64_t min_spheres) {
  return sphere_count >= min_spheres;
}

// Which fragments of dem.h5 a stage takes as its bodies: the same scene keys in every
// stage that does (thermal.formation.fragments, drift.fragments, outgassing.fragments,
// lightcurve.fragments): `escaping_only`, `minimum_mass` and `max_count` (the most
// massive first; dem.h5 is sorted by mass). Each stage has its own defaults.
struct FragmentSelection {
  bool escaping_only = false;
  double minimum_mass = 0.0;  // kg
  std::int64_t max_count = std::numeric_limits<std::int64_t>::max();
};

// Reads those keys from `node` (a stage's `fragments:` section); absent keys keep `defaults`.
FragmentSelection read_fragment_selection(ConfigNode& node, const FragmentSelection& defaults);

// The rows of dem.h5's fragment table a selection keeps, in table order: fragments
// under the rule (count >= min_spheres), of at least minimum_mass, escaping when
// escaping_only, for which `also` (a stage's own extra condition, when given) holds, at
// most max_count of them. The columns come from dem/schema/dem_artifact.hpp's reader.
std::vector<std::size_t> select_fragment_rows(const std::vector<std::int64_t>& count, const std::vector<double>& mass,
                                              const std::vector<std::int64_t>& escaping, std::int64_t min_spheres,
                                              const FragmentSelection& selection,
                                              const std::function<bool(std::size_t)>& also = {});

}  // namespace tidalfrag
