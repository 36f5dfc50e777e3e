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


// formation.source: the scene's body, or the selected fragments of dem.h5.
enum class PassageSource { scene, fragments };
// formation.exposure: when the surface starts to heat: at start_time, at periastron, or
// at each fragment's exposure time (source: fragments only).
enum class Exposure { start, periastron, fragment };
// rotation.mode: a fast rotator's average illumination, or a spinning surface.
enum class RotationMode { average, spin };
// output.spacing of the sample times (sample_times).
enum class TimeSpacing { asinh, linear };
// The scene's `thermal.effects` (docs/scene_thermal.md).
enum class ThermalEffect { latent_heat, rotation, conductivity_T, ice_retreat };

}  // namespace tidalfrag::thermal

template <>
struct tidalfrag::ChoiceTable<tidalfrag::thermal::ThermalEffect> {
  using E = thermal::ThermalEffect;
  static constexpr std::pair<E, const char*> entries[] = {{E::latent_heat, "latent_heat"},
                                                          {E::rotation, "rotation"},
                                                          {E::conductivity_T, "conductivity_T"},
                                                          {E::ice_retreat, "ice_retreat"}};
};

namespace tidalfrag::thermal {

using ThermalEffects = EffectSet<ThermalEffect>;

// The host-star passage (formation) and the Solar System passage share this shape.
struct PassageSettings {
  HostStar star;
  OrbitSpec orbit;
  double start_time = 0.0;  // s since periastron
  double end_time = 0.0;
  double initial_temperature = 10.0;
  Exposure exposure = Exposure::start;
  PassageSource source = PassageSource::scene;  // formation only
  FragmentSelection fragments;                  // source: fragments (core/fragment_rule.hpp)
  std::optional<std::pair<double, double>> observation_span;
};

struct OutputSettings {
  std::vector<double> depths;          // m
  long long samples = 2000;
  TimeSpacing spacing = TimeSpacing::asinh;
  double time_scale = constants::day;  // s, asinh spacing is linear within ~this of periastron
  std::vector<double> profile_times;   // s since periastron
};

struct ThermalSettings {
  ThermalEffects effects;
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
};

// Reads `section` (the scene's `thermal:` node); throws ConfigError pointing at the key.
ThermalSettings read_thermal_settings(ConfigNode section, const SceneHeader& scene);

// Output sample times over [start, end]: linear, or uniform in asinh(t / scale) so
// the periastron hours and the 10^5-day tails are both resolved.
std::vector<double> sample_times(double start, double end, long long count, TimeSpacing spacing,
                                 double scale);
// The same with the spacing by its scene name ("asinh", "linear").
std::vector<double> sample_times(double start, double end, long long count,
                                 const std::string& spacing, double scale);

}  // namespace tidalfrag::thermal

template <>
struct tidalfrag::ChoiceTable<tidalfrag::thermal::PassageSource> {
  using S = thermal::PassageSource;
  static constexpr std::pair<S, const char*> entries[] = {{S::scene, "scene"}, {S::fragments, "fragments"}};
};

template <>
struct tidalfrag::ChoiceTable<tidalfrag::thermal::Exposure> {
  using E = thermal::Exposure;
  static constexpr std::pair<E, const char*> entries[] = {
      {E::start, "start"}, {E::periastron, "periastron"}, {E::fragment, "fragment"}};
};

template <>
struct tidalfrag::ChoiceTable<tidalfrag::thermal::RotationMode> {
  using M = thermal::RotationMode;
  static constexpr std::pair<M, const char*> entries[] = {{M::average, "average"}, {M::spin, "spin"}};
};

template <>
struct tidalfrag::ChoiceTable<tidalfrag::thermal::TimeSpacing> {
  using T = thermal::TimeSpacing;
  static constexpr std::pair<T, const char*> entries[] = {{T::asinh, "asinh"}, {T::linear, "linear"}};
};
