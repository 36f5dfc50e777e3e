// The lightcurve stage on idealised bodies and on a small hand-made dem.h5: artifact
// contents, thread independence and clear errors for bad scene input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/scene.hpp"
#include "lightcurve/comparison.hpp"
#include "lightcurve/lightcurve_stage.hpp"
#include "tests/support/stage_artifact.hpp"

using namespace tidalfrag;

namespace {

const char* kHeader = R"(
name: lc_test
stages: [lightcurve]
seed: 3
star: {mass: 1 M_sun}
orbit: {periastron_distance: 0.2559 AU, eccentricity: 1.2011}
)";

std::filesystem::path scratch(const std::string& name) {
  auto dir = std::filesystem::path(TIDALFRAG_BINARY_DIR) / "test_scratch" / "lightcurve" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path run(const std::string& section, const std::filesystem::path& dir,
                          std::map<std::string, std::filesystem::path> inputs = {}, int threads = 1) {
  auto stage = make_lightcurve_stage();
  auto root = ConfigNode::load_string(std::string(kHeader) + section, "lc_test.yaml");
  auto header = read_scene_header(root, {"lightcurve"});
  stage->configure(root, header);
  root.check_all_used();
  return stage_testing::write_stage_artifact(*stage, header, root, dir, std::move(inputs), threads);
}

void expect_config_error(const std::string& section, const std::string& key) {
  auto stage = make_lightcurve_stage();
  auto root = ConfigNode::load_string(std::string(kHeader) + section, "lc_test.yaml");
  auto header = read_scene_header(root, {"lightcurve"});
  try {
    stage->configure(root, header);
    root.check_all_used();
    FAIL() << "no error for " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(e.key_path().find(key), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  }
}

const char* kIdeal = R"(
lightcurve:
  draws: 24
  mesh: {longitudes: 16, latitudes: 8}
  geometry: {duration: 2 d, samples: 193}
  fragments: {enabled: false}
  ideal:
    - {name: sphere, b_over_a: 1, c_over_a: 1}
    - {name: cigar, b_over_a: 0.1, c_over_a: 0.1, rotation_index: 0, spin_period: 8 h}
)";

}  // namespace

TEST(LightcurveStage, IdealBodiesArtifact) {
  const auto path = run(kIdeal, scratch("ideal"));
  ArtifactReader r(path, "tidalfrag.lightcurve");
  const auto amp = r.read_matrix("draws/amplitude");
  ASSERT_EQ(amp.rows, 2u);
  ASSERT_EQ(amp.cols, 24u);
  for (std::size_t j = 0; j < amp.cols; ++j) {
    EXPECT_LT(amp(0, j), 0.05);  // a (faceted) sphere: flat
    EXPECT_GT(amp(1, j), 0.0);
  }
  const auto p50 = r.read_doubles("bodies/amplitude_p50");
  EXPECT_GT(p50[1], 0.3);  // a 10:1 cigar at ~20 deg phase varies strongly for most draws
  const auto phase = r.read_doubles("geometry/phase_angle");
  ASSERT_EQ(phase.size(), 193u);
  EXPECT_NEAR(phase.front() * 180 / M_PI, 19.1, 0.5);
  EXPECT_EQ(r.read_strings("bodies/rotation_mode")[1], "principal");
  EXPECT_EQ(r.attribute("/", "effects"), "tumbling,moving_geometry");
  EXPECT_EQ(r.attribute("/", "geometry_kind"), "oumuamua_2017");  // the choices' names
  EXPECT_EQ(r.attribute("/", "scattering_law"), "mixed");
}

TEST(LightcurveStage, ResultsDoNotDependOnThreads) {
  const auto a = run(kIdeal, scratch("threads1"), {}, 1);
  const auto b = run(kIdeal, scratch("threads2"), {}, 2);
  ArtifactReader ra(a), rb(b);
  EXPECT_EQ(ra.read_matrix("draws/amplitude").data, rb.read_matrix("draws/amplitude").data);
  EXPECT_EQ(ra.read_matrix("draws/dominant_period").data, rb.read_matrix("draws/dominant_period").data);
}

TEST(LightcurveStage, ReadsFragmentsFromDem) {
  // A dem.h5 with one tumbling 3:2:1 fragment, its principal frame rotated in the dem frame.
  const auto dir = scratch("dem");
  const Eigen::Vector3d I = lightcurve::uniform_ellipsoid_moments(30, 20, 10) * 1e6;
  const Eigen::Matrix3d R = lightcurve::uniform_rotation(0.3, 0.8, 0.45);
  const Eigen::Vector3d omega_body(2e-4, 0.0, 1.5e-4);
  const Eigen::Vector3d L = R * I.cwiseProduct(omega_body);
  {
    Provenance p;
    p.schema_name = "tidalfrag.dem";
    ArtifactWriter w(dir / "dem.h5", p);
    Matrix moments{{I[0], I[1], I[2]}, 1, 3}, axes{std::vector<double>(9), 1, 9}, Lm{{L[0], L[1], L[2]}, 1, 3};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) axes.data[3 * i + k] = R(i, k);
    w.write_matrix("fragments/principal_moments", moments, "kg m^2", "test data");
    w.write_matrix("fragments/principal_axes", axes, "1", "test data");
    w.write_matrix("fragments/angular_momentum", Lm, "kg m^2/s", "test data");
    w.write("fragments/a", std::vector<double>{30}, "m", "test data");
    w.write("fragments/b", std::vector<double>{20}, "m", "test data");
    w.write("fragments/c", std::vector<double>{10}, "m", "test data");
    w.write("fragments/count", std::vector<std::int64_t>{500}, "1", "test data");
    w.write("fragments/escaping", std::vector<std::int64_t>{1}, "1", "test data");
    w.write("fragments/mass", std::vector<double>{3e10}, "kg", "test data");  // the shared selection reads it
    w.commit();
  }
  const auto path = run(R"(
lightcurve:
  draws: 8
  mesh: {longitudes: 16, latitudes: 8}
  geometry: {duration: 1 d, samples: 97}
)", dir, {{"dem", dir / "dem.h5"}});
  ArtifactReader r(path);
  EXPECT_EQ(r.read_strings("bodies/source")[0], "dem");
  EXPECT_EQ(r.read_ints("bodies/fragment_index")[0], 0);
  const lightcurve::TorqueFreeRotor rotor(I, Eigen::Matrix3d::Identity(), omega_body);
  EXPECT_EQ(r.read_strings("bodies/rotation_mode")[0], lightcurve::to_string(rotor.mode()));
  EXPECT_NEAR(r.read_doubles("bodies/rotation_period")[0], rotor.rotation_period(), 1e-9 * rotor.rotation_period());
  EXPECT_NEAR(r.read_doubles("bodies/precession_period")[0], rotor.precession_period(),
              1e-9 * rotor.precession_period());
}

TEST(LightcurveStage, FragmentsWithoutDemIsAClearError) {
  try {
    run("lightcurve: {draws: 2}\n", scratch("nodem"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fragments.enabled"), std::string::npos) << e.what();
  }
}

TEST(LightcurveStage, BadSceneInput) {
  expect_config_error("lightcurve:\n  fragments: {enabled: false}\n  ideal:\n    - {name: x, b_over_a: 0.2, c_over_a: 0.5}\n",
                      "c_over_a");
  expect_config_error("lightcurve:\n  geometry: {phase_angle: 20 deg}\n", "phase_angle");
  expect_config_error("lightcurve:\n  geometry: {start_date: 2017/10/25}\n", "start_date");
  expect_config_error("lightcurve:\n  effects: [tumbling, spin_up]\n", "effects");
  expect_config_error("lightcurve:\n  periodogram: {min_period: 10 min}\n", "min_period");
  expect_config_error("lightcurve:\n  match: {period_range: [9 h, 7 h]}\n", "period_range");
  expect_config_error("lightcurve:\n  fragments: {enabled: false}\n", "ideal");
  expect_config_error("lightcurve:\n  draw: 10\n", "draw");
}
