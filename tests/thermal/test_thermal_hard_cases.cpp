// Hard cases that must stay stable, effects, and the per-fragment source.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "scene_runner.hpp"
#include "tests/thermal/figure3a_case.hpp"
#include "thermal/thermal_run.hpp"

using namespace tidalfrag;
using namespace tidalfrag::thermal;

namespace {

constexpr double day = constants::day;

using FlybyCase = test_cases::Figure3aCase;
RunResult run_flyby(const FlybyCase& c) { return test_cases::run_figure3a_case(c); }

void expect_finite(const RunResult& r) {
  for (double T : r.final_profile) ASSERT_TRUE(std::isfinite(T));
  for (double T : r.surface_temperature) ASSERT_TRUE(std::isfinite(T));
  for (double z : r.deepest_front_depth) ASSERT_TRUE(std::isfinite(z));
  ASSERT_TRUE(std::isfinite(r.peak_surface_temperature));
}

const RunResult& reference_3a() {
  static const RunResult r = run_flyby(FlybyCase{});
  return r;
}

}  // namespace

TEST(HardCases, GrazingPassageAbove4000K) {
  FlybyCase c;
  c.star_mass = constants::M_sun;
  c.periastron = 7.0e8;  // ~1 R_sun: grazing the photosphere
  c.start = -2000 * day;
  c.end = 2000 * day;
  const RunResult r = run_flyby(c);
  expect_finite(r);
  EXPECT_GT(r.peak_surface_temperature, 4000.0);
  const double Teq = std::pow(0.99 * 1367.0 * std::pow(constants::AU / 7.0e8, 2) /
                                  (0.95 * constants::sigma_SB), 0.25);
  EXPECT_LT(r.peak_surface_temperature, Teq);  // conduction keeps it below equilibrium
  EXPECT_NEAR(r.peak_surface_time, 0.0, 3600.0);
}

TEST(HardCases, NearParabolicOrbitMatchesParabolic) {
  FlybyCase c;
  c.eccentricity = 1.0 - 1e-9;
  const RunResult r = run_flyby(c);
  expect_finite(r);
  for (std::size_t s = 0; s < 3; ++s)
    EXPECT_NEAR(r.deepest_front_depth[s] / reference_3a().deepest_front_depth[s], 1.0, 1e-3);
}

TEST(HardCases, VeryTightTolerance) {
  FlybyCase c;
  c.rtol = 1e-10;
  const RunResult r = run_flyby(c);
  expect_finite(r);
  for (std::size_t s = 0; s < 3; ++s)
    EXPECT_NEAR(r.deepest_front_depth[s] / reference_3a().deepest_front_depth[s], 1.0, 2e-3);
}

TEST(HardCases, LongTailAfterPeriastronStaysCheap) {
  FlybyCase c;
  c.start = 0.0;  // exposed at periastron, then the 110,000-day tail
  const RunResult r = run_flyby(c);
  expect_finite(r);
  EXPECT_LT(r.statistics.steps, 20000);
  EXPECT_NEAR(r.net_surface_energy / r.stored_heat_change, 1.0, 1e-6);
}

TEST(HardCases, MicronFirstCell) {
  FlybyCase c;
  c.first_cell = 1e-6;
  const RunResult r = run_flyby(c);
  expect_finite(r);
  for (std::size_t s = 0; s < 3; ++s)
    EXPECT_NEAR(r.deepest_front_depth[s] / reference_3a().deepest_front_depth[s], 1.0, 0.01);
}

TEST(Defaults, HalvingCellSizeChangesNoDepthByMoreThanOnePercent) {
  FlybyCase c;
  c.first_cell = 0.5e-5;
  c.growth = 1.025;  // twice the cells
  const RunResult r = run_flyby(c);
  for (std::size_t s = 0; s < 3; ++s)
    EXPECT_NEAR(r.deepest_front_depth[s] / reference_3a().deepest_front_depth[s], 1.0, 0.01)
        << paper_species()[s].name;
}

TEST(Defaults, DoublingColumnDepthChangesNothingByMoreThanOnePercent) {
  FlybyCase c;
  c.depth = 40.0;
  const RunResult r = run_flyby(c);
  for (std::size_t s = 0; s < 3; ++s)
    EXPECT_NEAR(r.deepest_front_depth[s] / reference_3a().deepest_front_depth[s], 1.0, 0.01)
        << paper_species()[s].name;
  EXPECT_NEAR(r.peak_surface_temperature / reference_3a().peak_surface_temperature, 1.0, 1e-3);
}

TEST(Effects, RotationAverageCoolsTheSurface) {
  FlybyCase c;
  c.start = -1000 * day;
  c.end = 1000 * day;
  const RunResult plain = run_flyby(c);
  c.options.illumination.factor = 0.25;
  const RunResult avg = run_flyby(c);
  // Near radiative equilibrium T scales as mu^(1/4).
  EXPECT_NEAR(avg.peak_surface_temperature / plain.peak_surface_temperature, std::pow(0.25, 0.25), 0.02);
  EXPECT_LT(avg.deepest_front_depth[0], plain.deepest_front_depth[0]);
}

TEST(Effects, LatentHeatCapsTheIceSurfaceTemperature) {
  FlybyCase c;
  c.start = -1000 * day;
  c.end = 1000 * day;
  c.options.latent_heat = SublimationCooling{};
  const RunResult r = run_flyby(c);
  expect_finite(r);
  // A free H2O ice surface cannot get much above ~200-400 K even at 2e7 W/m^2.
  EXPECT_LT(r.peak_surface_temperature, 500.0);
  EXPECT_GT(r.peak_surface_temperature, 150.0);
  EXPECT_LT(r.net_surface_energy, reference_3a().net_surface_energy);
}

TEST(Effects, TemperatureDependentConductivityCarriesHeatDeeper) {
  FlybyCase c;
  ConductivityLaw k;
  k.chi = 1.0;
  k.reference_temperature = 100.0;
  c.options.conductivity_law = k;
  const RunResult r = run_flyby(c);
  expect_finite(r);
  EXPECT_GT(r.deepest_front_depth[0], reference_3a().deepest_front_depth[0]);
}

TEST(Effects, EffectsOffCostNothing) {
  // A chi = 0 conductivity law is built but switched off: same work, same numbers.
  FlybyCase c;
  c.options.conductivity_law = ConductivityLaw{};
  const RunResult r = run_flyby(c);
  EXPECT_EQ(r.statistics.rhs_evaluations, reference_3a().statistics.rhs_evaluations);
  EXPECT_EQ(r.deepest_front_depth, reference_3a().deepest_front_depth);
}

TEST(Stage, FragmentsFromDemArtifactRunInParallel) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(TIDALFRAG_BINARY_DIR) / "test-out" / "thermal" / "fragments";
  fs::create_directories(dir);
  const fs::path dem = dir / "dem.h5";
  {
    Provenance p;
    p.schema_name = "tidalfrag.dem";
    ArtifactWriter w(dem, p);
    // Row 4 is a single sphere: heavy and escaping, but not a fragment under the
    // default rule (core/fragment_rule.hpp), so it gets no thermal run.
    w.write("fragments/mass", std::vector<double>{5e8, 3e8, 2e7, 5e5, 2e6}, "kg", "test data");
    w.write("fragments/escaping", std::vector<std::int64_t>{1, 0, 1, 1, 1}, "1", "test data");
    w.write("fragments/periastron_distance", std::vector<double>{3.5e8, 3.5e8, 3.6e8, 3.5e8, 3.5e8}, "m",
        "test data");
    w.write("fragments/eccentricity", std::vector<double>{1.0001, 0.9999, 1.001, 1.0, 1.0001}, "1",
        "test data");
    w.write("fragments/exposure_time", std::vector<double>{-153000 * day, 3 * 3600.0, 600.0, 0.0, 0.0}, "s",
        "test data");
    w.write("fragments/count", std::vector<std::int64_t>{5000, 3000, 200, 5, 1}, "1", "test data");
    w.commit();
  }
  auto root = ConfigNode::load_string(R"(
name: fragments
stages: [thermal]
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}
thermal:
  output: {samples: 50}
  formation:
    start_time: -2000 d
    end_time: 2000 d
    initial_temperature: 20 K
    source: fragments
    fragments: {escaping_only: true, minimum_mass: 1e6 kg, max_count: 8}
)", "fragments.yaml");
  const fs::path out = test_support::run_thermal_on_dem(root, dem, dir);
  ArtifactReader r(out, "tidalfrag.thermal");
  const auto runs = r.list("formation");
  ASSERT_EQ(runs.size(), 2u);  // fragments 0 and 2 escape and exceed 1e6 kg (row 4 is one sphere)
  EXPECT_EQ(r.attribute_double("formation/run_000", "fragment_index"), 0.0);
  EXPECT_EQ(r.attribute_double("formation/run_001", "fragment_index"), 2.0);
  EXPECT_EQ(r.attribute_double("formation/run_000", "start_time"), -2000 * day);  // clamped to the run
  EXPECT_EQ(r.attribute_double("formation/run_001", "start_time"), 600.0);
  // Exposed after periastron: a cooler, shallower history than the parent surface.
  EXPECT_LT(r.read_doubles("formation/run_001/deepest_front_depth")[0],
            r.read_doubles("formation/run_000/deepest_front_depth")[0]);
}

TEST(Stage, MissingDemArtifactIsAClearError) {
  auto root = ConfigNode::load_string(R"(
name: nodem
stages: [thermal]
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m}
thermal:
  formation: {start_time: -10 d, end_time: 10 d, source: fragments}
)", "nodem.yaml");
  try {
    test_support::run_thermal_scene(root, "nodem");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dem.h5"), std::string::npos) << e.what();
  }
}

TEST(Effects, SpinGivesADayNightCycle) {
  ConstantFlux flux(1367.0);
  DepthGridSpec gs;
  gs.depth = 0.2;
  HeatColumnOptions o;
  o.illumination.spin_period = 8 * 3600.0;
  const HeatColumn col(make_depth_grid(gs), ThermalMaterial{}, flux, o);
  RunSpec s;
  s.start_time = 0.0;
  s.end_time = 20 * o.illumination.spin_period;
  s.initial_temperature = 200.0;
  for (int i = 0; i <= 200; ++i) s.output_times.push_back(s.end_time - o.illumination.spin_period * i / 200.0);
  std::reverse(s.output_times.begin(), s.output_times.end());
  const RunResult r = run_thermal(col, s);
  const auto [lo, hi] = std::minmax_element(r.surface_temperature.begin(), r.surface_temperature.end());
  const double Teq = std::pow(0.99 * 1367.0 / (0.95 * constants::sigma_SB), 0.25);
  EXPECT_GT(*hi, 0.9 * Teq);  // low thermal inertia: noon close to equilibrium
  EXPECT_LT(*lo, 0.5 * *hi);  // and a cold night
}

TEST(Stage, SceneWithAllEffectsConfiguresAndRuns) {
  auto root = ConfigNode::load_string(R"(
name: effects
stages: [thermal]
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m}
thermal:
  effects: [latent_heat, rotation, conductivity_T]
  rotation: {mode: average}
  conductivity_T: {chi: 0.5, reference_temperature: 150 K}
  latent_heat: {ice_fraction: 0.1}
  output: {samples: 100}
  formation: {start_time: -300 d, end_time: 300 d}
)", "effects.yaml");
  const auto path = test_support::run_thermal_scene(root, "effects");
  ArtifactReader r(path, "tidalfrag.thermal");
  const double peak = r.read_scalar("formation/run_000/peak_surface_temperature");
  EXPECT_TRUE(std::isfinite(peak));
  EXPECT_LT(peak, reference_3a().peak_surface_temperature);
  EXPECT_NEAR(r.attribute_double("/", "illumination"), 0.25, 1e-15);
}
