#pragma once
// The contract of thermal.h5 (schema tidalfrag.thermal), written by the thermal stage
// (thermal/thermal_output.cpp) and read by the outgassing stage and the pipeline
// (docs/artifacts.md). One group per run, formation/run_NNN and passage/run_NNN; the
// dataset names below are inside a run's group. Header-only, core only.
#include <string>

#include "core/schema.hpp"

namespace tidalfrag::thermal_artifact {

inline constexpr const char* kFormation = "formation";
inline constexpr const char* kPassage = "passage";

inline const DatasetSpec species_names{"species_names", "1", "species, in the column order of front_depth"};
inline const DatasetSpec deepest_front_depth{
    "deepest_front_depth", "m", "deepest depth ever at or above the species temperature; ice below survives"};
inline const DatasetSpec peak_surface_temperature{"peak_surface_temperature", "K",
                                                  "highest surface temperature of the run"};
inline const DatasetSpec observation_span{"observation_span", "s", "since perihelion"};
inline const DatasetSpec observation_front_depth{"observation_front_depth", "m",
                                                 "deepest front depth reached by the end of the observation span"};
inline const DatasetSpec observation_start_front_depth{
    "observation_start_front_depth", "m",
    "deepest front depth reached by the start of the observation span (ice above it "
    "sublimated before the observations)"};
// Attribute of a run's group: the dem.h5 fragment row it heats (-1: the scene's body).
inline constexpr const char* kFragmentIndexAttribute = "fragment_index";
// Root attribute: the mean illumination factor of the runs' surface.
inline constexpr const char* kMeanIlluminationAttribute = "mean_illumination";

// The path of a run's dataset: "formation/run_000/deepest_front_depth".
inline std::string in_run(const std::string& run_group, const DatasetSpec& d) { return run_group + "/" + d.name; }

inline const ArtifactSchema& schema() {
  static const ArtifactSchema s{"tidalfrag.thermal", 1, {}, {}, {}};
  return s;
}

}  // namespace tidalfrag::thermal_artifact
