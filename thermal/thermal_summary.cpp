#include "thermal/thermal_summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "core/number_format.hpp"
#include "thermal/schema/thermal_artifact.hpp"

namespace tidalfrag::thermal {

namespace {
// The shape a summary line needs, checked before it is indexed (a crafted or damaged
// thermal.h5 must give an error naming the dataset, never a read out of bounds).
void require(bool ok, const ArtifactReader& r, const std::string& dataset, const std::string& expected,
             const std::string& found) {
  if (!ok)
    throw ArtifactError(r.path().string() + ": dataset '" + dataset + "' holds " + found + "; expected " + expected +
                        " (the file is damaged or was not written by tidalfrag; rerun the thermal stage)");
}

std::string shape_text(const Matrix& m) { return std::to_string(m.rows) + " x " + std::to_string(m.cols); }
}  // namespace

std::string thermal_summary(const ArtifactReader& r) {
  namespace t = thermal_artifact;
  std::ostringstream out;
  for (const std::string phase : {t::kFormation, t::kPassage}) {
    if (!r.has(phase)) continue;
    for (const auto& run : r.list(phase)) {
      const std::string g = phase + "/" + run;
      if (!r.has(t::in_run(g, t::species_names))) continue;
      const auto names = r.read_strings(t::in_run(g, t::species_names));
      const auto path_of = [&](const DatasetSpec& d) { return t::in_run(g, d); };
      const auto deepest = r.has(path_of(t::deepest_front_depth)) ? r.read_doubles(path_of(t::deepest_front_depth))
                                                                  : std::vector<double>{};
      const auto obs = r.has(path_of(t::observation_front_depth)) ? r.read_doubles(path_of(t::observation_front_depth))
                                                                  : std::vector<double>{};
      out << phase << " " << run;
      if (r.has(path_of(t::peak_surface_temperature))) {
        const auto peak = r.read_doubles(path_of(t::peak_surface_temperature));
        require(peak.size() == 1, r, path_of(t::peak_surface_temperature), "one value",
                std::to_string(peak.size()) + " values");
        out << ": peak surface " << printf_number(peak[0], "%.0f") << " K";
      }
      out << "; deepest fronts:";
      for (std::size_t i = 0; i < names.size() && i < deepest.size(); ++i)
        out << " " << names[i] << " " << printf_number(deepest[i], "%.3g") << " m";
      if (!obs.empty()) {
        out << "; during observation:";
        for (std::size_t i = 0; i < names.size() && i < obs.size(); ++i)
          out << " " << names[i] << " " << printf_number(obs[i], "%.3g") << " m";
      }
      if (r.has(path_of(t::ice_table_depth))) {  // effect ice_retreat: where the ice went
        const auto ice = r.read_strings(path_of(t::ice_species_names));
        const Matrix z = r.read_matrix(path_of(t::ice_table_depth)), lost = r.read_matrix(path_of(t::ice_lost));
        const auto z0 = r.read_doubles(path_of(t::ice_initial_table_depth));
        const std::string per_species = "a row per time and a column per ice species (" + std::to_string(ice.size()) + ")";
        require(z.rows > 0 && z.cols == ice.size(), r, path_of(t::ice_table_depth), per_species, shape_text(z));
        require(lost.rows == z.rows && lost.cols == z.cols, r, path_of(t::ice_lost), "the shape of ice table depth, " +
                shape_text(z), shape_text(lost));
        require(z0.size() == ice.size(), r, path_of(t::ice_initial_table_depth), "one value per ice species",
                std::to_string(z0.size()) + " values");
        out << "; ice tables:";
        for (std::size_t k = 0; k < ice.size(); ++k)
          out << " " << ice[k] << " " << printf_number(z0[k], "%.3g") << " -> "
              << printf_number(z(z.rows - 1, k), "%.3g") << " m (" << printf_number(lost(lost.rows - 1, k), "%.3g")
              << " kg/m^2 lost)";
      }
      out << "\n";
    }
  }
  return out.str();
}

std::vector<Headline> thermal_headlines(const ArtifactReader& r) {
  namespace t = thermal_artifact;
  std::vector<Headline> out;
  for (const std::string phase : {t::kFormation, t::kPassage}) {
    if (!r.has(phase)) continue;
    double peak = std::nan("");
    std::vector<std::pair<std::string, double>> deepest;  // species, in the first run's order
    for (const auto& run : r.list(phase)) {
      const std::string g = phase + "/" + run;
      if (!r.has(t::in_run(g, t::species_names))) continue;
      const auto values_of = [&](const DatasetSpec& d) {
        const std::string path = t::in_run(g, d);
        return r.has(path) ? r.read_doubles(path) : std::vector<double>{};
      };
      for (double p : values_of(t::peak_surface_temperature))
        if (std::isfinite(p) && !(peak >= p)) peak = p;
      const auto names = r.read_strings(t::in_run(g, t::species_names));
      const auto depth = values_of(t::deepest_front_depth);
      for (std::size_t i = 0; i < names.size() && i < depth.size(); ++i) {
        auto known = std::find_if(deepest.begin(), deepest.end(), [&](const auto& e) { return e.first == names[i]; });
        if (known == deepest.end()) deepest.push_back({names[i], depth[i]});
        else if (!(known->second >= depth[i])) known->second = depth[i];
      }
    }
    out.push_back({phase + ".peak_surface_temperature", peak, "K", "the hottest peak surface temperature of the " +
                   phase + " runs"});
    for (const auto& [species, depth] : deepest)
      out.push_back({phase + ".deepest_front." + species, depth, "m",
                     "the deepest " + species + " sublimation front of the " + phase + " runs"});
  }
  return out;
}

}  // namespace tidalfrag::thermal
