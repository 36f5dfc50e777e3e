#include "dynamics/thermal_depths.hpp"

#include <algorithm>
#include <cmath>

#include "core/artifact.hpp"
#include "thermal/schema/thermal_artifact.hpp"

namespace tidalfrag::dynamics {

namespace t = thermal_artifact;

namespace {
std::size_t species_column(const ArtifactReader& in, const std::string& run,
                           const std::string& species) {
  const auto names = in.read_strings(t::in_run(run, t::species_names));
  const auto it = std::find(names.begin(), names.end(), species);
  if (it == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw ArtifactError(in.path().string() + ": run " + run + " has no species '" + species +
                        "' (it has: " + known + "); set outgassing.inventory.species");
  }
  return static_cast<std::size_t>(it - names.begin());
}
// The species' columns of a run's ice/ tables; none if the species has no table.
std::optional<ModelProduction> read_production(const ArtifactReader& in, const std::string& run,
                                               const std::string& species) {
  const auto names = in.read_strings(t::in_run(run, t::ice_species_names));
  const auto it = std::find(names.begin(), names.end(), species);
  if (it == names.end()) return std::nullopt;
  const auto k = static_cast<std::size_t>(it - names.begin());
  ModelProduction m;
  m.time = in.read_doubles(run + "/time");
  const Matrix flux = in.read_matrix(t::in_run(run, t::ice_flux));
  const Matrix left = in.read_matrix(t::in_run(run, t::ice_remaining));
  if (flux.rows != m.time.size() || left.rows != m.time.size() || flux.cols != names.size() ||
      left.cols != names.size())
    throw ArtifactError(in.path().string() + ": " + run + "/ice tables do not match the run's times and species");
  for (std::size_t i = 0; i < m.time.size(); ++i) {
    m.flux.push_back(flux(i, k));
    m.remaining.push_back(left(i, k));
  }
  if (!std::is_sorted(m.time.begin(), m.time.end()))
    throw ArtifactError(in.path().string() + ": " + run + "/time is not increasing");
  return m;
}
}  // namespace

ThermalDepths read_thermal_depths(const std::filesystem::path& thermal, const std::string& species) {
  ArtifactReader in(thermal, t::schema().name, t::schema().version);
  ThermalDepths d;
  if (in.has(t::kFormation)) {
    for (const auto& run : in.list(t::kFormation)) {
      const std::string g = std::string(t::kFormation) + "/" + run;
      const auto col = species_column(in, g, species);
      d.formation_dry_depth.push_back(in.read_doubles(t::in_run(g, t::deepest_front_depth)).at(col));
      d.formation_fragment.push_back(
          in.has_attribute(g, t::attr::fragment_index.name)
              ? static_cast<long long>(std::llround(in.attribute_double(g, t::attr::fragment_index.name)))
              : -1);
    }
  }
  const std::string p = std::string(t::kPassage) + "/run_000";
  if (in.has(p) && in.has(t::in_run(p, t::observation_front_depth))) {
    const auto col = species_column(in, p, species);
    d.observation_depth = in.read_doubles(t::in_run(p, t::observation_front_depth)).at(col);
    if (in.has(t::in_run(p, t::observation_start_front_depth)))
      d.observation_start_depth = in.read_doubles(t::in_run(p, t::observation_start_front_depth)).at(col);
    if (in.has(t::in_run(p, t::ice_flux))) d.production = read_production(in, p, species);
    if (in.has(t::in_run(p, t::observation_span))) {
      const auto span = in.read_doubles(t::in_run(p, t::observation_span));
      if (span.size() == 2) d.observation_span = std::make_pair(span[0], span[1]);
    }
  }
  if (in.has_attribute("/", t::attr::mean_illumination.name))
    d.mean_illumination = in.attribute_double("/", t::attr::mean_illumination.name);
  return d;
}

std::optional<double> ThermalDepths::dry_depth_for(long long fragment_index) const {
  if (formation_dry_depth.empty()) return std::nullopt;
  for (std::size_t i = 0; i < formation_fragment.size(); ++i)
    if (formation_fragment[i] == fragment_index && fragment_index >= 0) return formation_dry_depth[i];
  for (std::size_t i = 0; i < formation_fragment.size(); ++i)
    if (formation_fragment[i] < 0) return formation_dry_depth[i];
  return *std::max_element(formation_dry_depth.begin(), formation_dry_depth.end());
}

}  // namespace tidalfrag::dynamics
