// The drift stage end to end: scene -> drift.h5, errors, dem input, population.
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "core/tidal.hpp"
#include "dynamics/drift_physics.hpp"
#include "dynamics/drift_stage.hpp"
#include "stage_runner.hpp"

using namespace tidalfrag;
namespace c = tidalfrag::constants;

namespace {
using D = std::vector<double>;
std::string scene(const std::string& drift) { return std::string(dyntest::kSceneHeader) + drift; }

void expect_config_error(const std::string& yaml, const std::string& key) {
  auto stage = make_drift_stage();
  auto root = ConfigNode::load_string(yaml, "bad.yaml");
  try {
    dyntest::configure_scene(*stage, root);
    FAIL() << "accepted a scene that should fail at " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(e.key_path().find(key), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  }
}
}  // namespace

TEST(DriftStage, SingleBodyArtifactHasSpeedsTerminalSpeedsAndSpinTimes) {
  const auto dir = dyntest::scratch_dir("drift_single");
  auto stage = make_drift_stage();
  const auto path = dyntest::run_stage(*stage, scene(R"(
drift:
  effects: [galactic_heating, gas_drag]
  age: 30 Gyr
  output_points: 31
  body: {semi_major_axis: 100 m, semi_minor_axis: 10 m, density: 1000 kg/m^3, spin_period: 5 h,
         intermediate_axis: 10 m}
  ism:
    phases:
      - {name: cloud, number_density: 1e10 m^-3, magnetic_field: 1 nT, residence_fraction: 1}
)"), dir);
  ArtifactReader in(path, "tidalfrag.drift");
  EXPECT_EQ(in.attribute("/", "effects"), "galactic_heating,gas_drag");
  EXPECT_EQ(in.attribute("/", "body_source"), "scene");  // the choice's name, as before it was an enum
  const auto speed = in.read_matrix("bodies/speed");
  EXPECT_EQ(speed.rows, 1u);
  EXPECT_EQ(speed.cols, 31u);
  EXPECT_EQ(speed(0, 0), 0.0);
  const double vfin = in.read_doubles("bodies/final_speed")[0];
  const double vdrag = in.read_doubles("bodies/terminal_speed_gas_drag")[0];
  EXPECT_NEAR(vfin / vdrag, 1.0, 1e-6);
  EXPECT_NEAR(vdrag / 1e3, 9.8, 0.05);
  EXPECT_NEAR(in.read_doubles("bodies/terminal_speed_alfven")[0] / 1e4, 7.9, 0.05);
  EXPECT_NEAR(speed(0, 30), vfin, 1e-9 * vfin);
  EXPECT_TRUE(std::isfinite(in.read_doubles("bodies/time_to_terminal")[0]));
  EXPECT_EQ(in.units("bodies/harris_damping_time"), "s");
  // D = 2 (100 * 10 * 10)^(1/3) = 43 m, P = 5 h.
  const double D = 2.0 * std::cbrt(1e4);
  EXPECT_NEAR(in.read_doubles("bodies/harris_damping_time")[0] / c::Gyr,
              125.0 / (17.0 * 17.0 * 17.0 * (D / 1e3) * (D / 1e3)), 1e-9);
  EXPECT_GT(in.read_doubles("bodies/alfven_spin_down_time")[0], 3 * c::Gyr);
}

TEST(DriftStage, SceneErrorsPointAtTheKey) {
  expect_config_error(scene("drift: {age: 1 Gyr, body: {semi_major_axis: 5 m, semi_minor_axis: 10 m}}\n"),
                      "semi_minor_axis");
  expect_config_error(scene("drift: {age: 1 Gyr, body: {semi_minor_axis: -10 m}}\n"), "semi_minor_axis");
  expect_config_error(scene("drift: {age: 0 Gyr}\n"), "age");
  expect_config_error(scene("drift: {age: 1 Gyr, effects: [gas_drag, magnetic_braking]}\n"), "effects");
  expect_config_error(scene("drift: {age: 1 Gyr, ism: {phases: [{name: a, number_density: 1e6, "
                            "magnetic_field: 1 nT, residence_fraction: 0.5}]}}\n"),
                      "phases");
  expect_config_error(scene("drift: {age: 1 Gyr, agee: 2}\n"), "agee");
}

TEST(DriftStage, FragmentsFromDemArtifact) {
  const auto dir = dyntest::scratch_dir("drift_dem");
  {
    Provenance p;
    p.schema_name = "tidalfrag.dem";
    ArtifactWriter w(dir / "dem.h5", p);
    w.write("fragments/mass", D{5e7, 2e7, 1e5}, "kg", "test data");
    w.write("fragments/a", D{120.0, 80.0, 5.0}, "m", "test data");
    w.write("fragments/b", D{30.0, 20.0, 4.0}, "m", "test data");
    w.write("fragments/c", D{12.0, 10.0, 3.0}, "m", "test data");
    w.write("fragments/bulk_density", D{1000.0, 1100.0, 1000.0}, "kg/m^3", "test data");
    w.write("fragments/v_infinity", D{2e4, 0.0, 3e4}, "m/s", "test data");
    w.write("fragments/escaping", std::vector<std::int64_t>{1, 0, 1}, "1", "test data");
    w.write("fragments/effective_spin_period", D{5 * c::hour, 10 * c::hour, 2 * c::hour}, "s", "test data");
    w.write("fragments/count", std::vector<std::int64_t>{500, 200, 3}, "1", "test data");
    w.commit();
  }
  auto stage = make_drift_stage();
  const auto path = dyntest::run_stage(*stage, scene(R"(
drift:
  age: 1 Gyr
  output_points: 5
  body: {source: dem}
  fragments: {escaping_only: true, minimum_mass: 1e6 kg}
)"), dir, {{"dem", dir / "dem.h5"}});
  ArtifactReader in(path);
  const auto idx = in.read_ints("bodies/fragment_index");
  ASSERT_EQ(idx.size(), 1u);  // only fragment 0 escapes and is >= 1e6 kg
  EXPECT_EQ(idx[0], 0);
  EXPECT_EQ(in.read_matrix("bodies/speed")(0, 0), 2e4);
  const double D = 2 * std::cbrt(120.0 * 30 * 12);
  EXPECT_NEAR(in.read_doubles("bodies/harris_damping_time")[0],
              tidal::tumbling_damping_time(5 * c::hour, D, 17.0), 1e-6 * c::Gyr);
  // Without the artifact the stage says what to do.
  auto again = make_drift_stage();
  EXPECT_THROW(dyntest::run_stage(*again, scene("drift: {age: 1 Gyr, body: {source: dem}}\n"),
                                  dyntest::scratch_dir("drift_dem_missing")),
               std::runtime_error);
}

// A dem.h5 with a heavy escaping single sphere (row 0) and a two-sphere fragment (row 1),
// under the fragment rule recorded in the file (core/fragment_rule.hpp).
std::filesystem::path dem_with_single_sphere(const std::string& name, std::int64_t min_spheres) {
  const auto dir = dyntest::scratch_dir(name);
  Provenance p;
  p.schema_name = "tidalfrag.dem";
  ArtifactWriter w(dir / "dem.h5", p);
  w.set_attribute("/", "fragment_min_spheres", min_spheres, "1");
  w.write("fragments/mass", D{4e7, 3e7}, "kg", "test data");
  w.write("fragments/count", std::vector<std::int64_t>{1, 2}, "1", "test data");
  w.write("fragments/a", D{20.0, 30.0}, "m", "test data");
  w.write("fragments/b", D{20.0, 15.0}, "m", "test data");
  w.write("fragments/c", D{20.0, 14.0}, "m", "test data");
  w.write("fragments/bulk_density", D{1000.0, 1000.0}, "kg/m^3", "test data");
  w.write("fragments/v_infinity", D{2e4, 1e4}, "m/s", "test data");
  w.write("fragments/escaping", std::vector<std::int64_t>{1, 1}, "1", "test data");
  w.write("fragments/effective_spin_period", D{5 * c::hour, 6 * c::hour}, "s", "test data");
  w.commit();
  return dir;
}

TEST(DriftStage, SingleSpheresAreNotHandedOnAsBodies) {
  const std::string text = "drift:\n  age: 1 Gyr\n  output_points: 3\n  body: {source: dem}\n"
                           "  fragments: {escaping_only: true, minimum_mass: 1e6 kg}\n";
  {  // the default rule (2 spheres): only the pair drifts
    const auto dir = dem_with_single_sphere("drift_single_default", 2);
    auto stage = make_drift_stage();
    ArtifactReader in(dyntest::run_stage(*stage, scene(text), dir, {{"dem", dir / "dem.h5"}}));
    EXPECT_EQ(in.read_ints("bodies/fragment_index"), (std::vector<std::int64_t>{1}));
  }
  {  // a scene that counts single spheres gets both
    const auto dir = dem_with_single_sphere("drift_single_one", 1);
    auto stage = make_drift_stage();
    ArtifactReader in(dyntest::run_stage(*stage, scene(text), dir, {{"dem", dir / "dem.h5"}}));
    EXPECT_EQ(in.read_ints("bodies/fragment_index"), (std::vector<std::int64_t>{0, 1}));
  }
  {  // a rule of 3 spheres leaves nothing, and the error names the key
    const auto dir = dem_with_single_sphere("drift_single_three", 3);
    auto stage = make_drift_stage();
    try {
      dyntest::run_stage(*stage, scene(text), dir, {{"dem", dir / "dem.h5"}});
      ADD_FAILURE() << "expected an error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("min_spheres"), std::string::npos) << e.what();
    }
  }
}

TEST(DriftStage, PopulationIsReproducibleAcrossThreadCounts) {
  const std::string yaml = scene(R"(
drift:
  age: 2 Gyr
  output_points: 2
  ism: {history: random, cycle_time: 50 Myr}
  population: {count: 24, minimum_size: 2 m, maximum_size: 2 km, size_bins: 4}
)");
  auto s1 = make_drift_stage();
  auto s2 = make_drift_stage();
  const auto p1 = dyntest::run_stage(*s1, yaml, dyntest::scratch_dir("drift_pop1"), {}, 1);
  const auto p2 = dyntest::run_stage(*s2, yaml, dyntest::scratch_dir("drift_pop2"), {}, 2);
  ArtifactReader a(p1), b(p2);
  const auto va = a.read_doubles("population/final_speed");
  const auto vb = b.read_doubles("population/final_speed");
  ASSERT_EQ(va.size(), 24u);
  EXPECT_EQ(va, vb);
  EXPECT_EQ(a.read_doubles("population/c"), b.read_doubles("population/c"));
  const auto count = a.read_ints("population/bin_count");
  std::int64_t total = 0;
  for (auto n : count) total += n;
  EXPECT_EQ(total, 24);
  for (double v : va) {
    EXPECT_GT(v, 0.0);
    EXPECT_LE(v, a.read_scalar("population/stellar_dispersion_at_age") * (1 + 1e-9));
  }
}
