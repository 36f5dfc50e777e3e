#pragma once
// The scene's `thermal:` section, validated and in SI (keys: docs/scene_thermal.md).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "core/scene.hpp"
#include "thermal/depth_grid.hpp"
#include "thermal/front_tracking.hpp"
#include "thermal/heat_column.hpp"

namespace tidalfrag::thermal {


// The host-star passage (formation) and the Solar System passage share this shape.
struct PassageSettings {
  HostStar star;
  OrbitSpec orbit;
  double start_time = 0.0;  // s since periastron
  double end_time = 0.0;
  double initial_temperature = 10.0;
  std::string exposure = "start";   // start | periastron | fragment
  std::string source = "scene";     // scene | fragments (formation only)
  FragmentSelection fragments;      // source: fragments (core/fragment_rule.hpp)
  std::optional<std::pair<double, double>> observation_span;
};

struct OutputSettings {
  std::vector<double> depths;          // m
  long long samples = 2000;
  std::string spacing = "asinh";       // asinh | linear
  double time_scale = constants::day;  // s, asinh spacing is linear within ~this of periastron
  std::vector<double> profile_times;   // s since periastron
};

struct ThermalSettings {
  std::vector<std::string> effects;
  ThermalMaterial material;
  HeatColumnOptions column;           // illumination, conductivity law, latent heat
  DepthGridSpec grid_spec;
  DepthGrid grid;                     // built at configure time, so a bad grid fails early
  double rtol = 1e-6;
  double atol = 1e-6;                 // K
  long long max_steps = 5'000'000;
  std::vector<Species> species;
  OutputSettings output;
  std::optional<PassageSettings> formation;
  std::optional<PassageSettings> passage;

  bool has(const std::string& effect) const;
};

inline const std::vector<std::string>& known_thermal_effects() {
  static const std::vector<std::string> e{"latent_heat", "rotation", "conductivity_T", "ice_retreat"};
  return e;
}

// Reads `section` (the scene's `thermal:` node); throws ConfigError pointing at the key.
ThermalSettings read_thermal_settings(ConfigNode section, const SceneHeader& scene);

// Output sample times over [start, end]: linear, or uniform in asinh(t / scale) so
// the periastron hours and the 10^5-day tails are both resolved.
std::vector<double> sample_times(double start, double end, long long count,
                                 const std::string& spacing, double scale);

}  // namespace tidalfrag::thermal
