#pragma once
// The `drift:` scene section, validated and in SI (documented key by key in
// docs/scene_dynamics.md).
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/fragment_rule.hpp"
#include "dynamics/drift_integrator.hpp"
#include "dynamics/drift_physics.hpp"
#include "dynamics/ism_history.hpp"

namespace tidalfrag::dynamics {

// Which fragments of dem.h5 a dynamics stage analyses: core/fragment_rule.hpp.
using tidalfrag::FragmentSelection;

// body.source of drift and outgassing: the scene's one body, or the selected fragments
// of dem.h5.
enum class BodySource { scene, dem };
// drift.fragments.initial_speed: each fragment's v_infinity, or the scene's initial_speed.
enum class FragmentSpeed { v_infinity, scene };

struct PopulationSettings {
  long long count = 0;           // 0: no population run
  double age = 0.0;              // s
  double minimum_size = 1.0;     // c, m
  double maximum_size = 1e3;     // c, m
  double size_index = 3.5;       // dN/dc ~ c^-q
  double minimum_aspect = 0.1;   // c/a
  double maximum_aspect = 1.0;
  double density = 1000.0;       // kg/m^3
  double initial_speed = 0.0;    // m/s
  double reference_speed = 1e4;  // 'Oumuamua's speed relative to the LSR, m/s
  int size_bins = 12;
};

struct DriftSettings {
  DriftEffects effects = DriftEffects::all();
  StellarHeating heating;
  double drag_coefficient = 1.0;
  double age = 0.0;
  double initial_speed = 0.0;
  double terminal_tolerance = 1e-2;
  int output_points = 201;

  BodySource body_source = BodySource::scene;
  FragmentSelection fragments;
  FragmentSpeed fragment_speed = FragmentSpeed::v_infinity;
  double semi_major_axis = 100.0, intermediate_axis = 10.0, semi_minor_axis = 10.0;
  double density = 1000.0;
  double spin_period = 8.0 * constants::hour;

  HistoryKind history = HistoryKind::averaged;
  double cycle_time = 0.0;
  std::vector<IsmPhase> phases;

  double inclination = 1.5707963267948966;  // theta between spin axis and field
  double damping_constant = 17.0;           // Harris C_d

  IntegratorSettings integrator;
  PopulationSettings population;
};

// The paper's three ISM phases (warm, cold neutral, molecular cloud).
std::vector<IsmPhase> default_ism_phases();

// One body's drift problem under these settings: `body` ejected at `initial_speed`,
// integrated for `age` through an ISM history drawn from `rng` (build_history).
DriftProblem make_drift_problem(const DriftSettings& s, const DriftBody& body, double initial_speed, double age,
                                gsl_rng* rng);

// Reads `drift` from the scene root (errors point at the offending key).
DriftSettings read_drift_settings(ConfigNode section);

}  // namespace tidalfrag::dynamics

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dynamics::BodySource> {
  using B = dynamics::BodySource;
  static constexpr std::pair<B, const char*> entries[] = {{B::scene, "scene"}, {B::dem, "dem"}};
};

template <>
struct tidalfrag::ChoiceTable<tidalfrag::dynamics::FragmentSpeed> {
  using F = dynamics::FragmentSpeed;
  static constexpr std::pair<F, const char*> entries[] = {{F::v_infinity, "v_infinity"}, {F::scene, "scene"}};
};
