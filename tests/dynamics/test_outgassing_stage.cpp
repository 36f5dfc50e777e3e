// The outgassing stage: depths from the scene or from thermal.h5, verdict numbers.
#include <gtest/gtest.h>

#include "core/constants.hpp"
#include "dynamics/outgassing_stage.hpp"
#include "stage_runner.hpp"

using namespace tidalfrag;
namespace c = tidalfrag::constants;

namespace {
using D = std::vector<double>;
std::string scene(const std::string& s) { return std::string(dyntest::kSceneHeader) + s; }

void write_thermal(const std::filesystem::path& path) {
  Provenance p;
  p.schema_name = "tidalfrag.thermal";
  ArtifactWriter w(path, p);
  for (auto [run, idx, h2o] : {std::tuple{"formation/run_000", -1, 0.2},
                               std::tuple{"formation/run_001", 0, 0.1}}) {
    w.write_strings(std::string(run) + "/species_names", {"CO", "CO2", "H2O"});
    w.write(std::string(run) + "/deepest_front_depth", D{3.0, 0.5, h2o}, "m");
    w.set_attribute(run, "fragment_index", static_cast<std::int64_t>(idx));
  }
  w.write_strings("passage/run_000/species_names", {"CO", "CO2", "H2O"});
  w.write("passage/run_000/observation_front_depth", D{4.0, 0.5, 0.4}, "m");
  w.write("passage/run_000/observation_span", D{39.5 * c::day, 114.5 * c::day}, "s");
  w.commit();
}
}  // namespace

TEST(OutgassingStage, NominalOumuamuaWithSceneDepths) {
  auto stage = make_outgassing_stage();
  const auto path = dyntest::run_stage(*stage, scene(R"(
outgassing:
  inventory: {dry_depth: 0.2 m, reached_depth: 0.4 m, ice_mass_fraction: 0.5}
)"), dyntest::scratch_dir("outgassing_nominal"));
  ArtifactReader in(path, "tidalfrag.outgassing");
  EXPECT_NEAR(in.read_doubles("bodies/required_rate_1AU")[0], 0.70, 0.005);
  EXPECT_NEAR(in.read_doubles("bodies/maximum_rate_1AU_projected")[0], 1.37, 0.005);
  EXPECT_LT(in.read_doubles("bodies/maximum_rate_1AU_averaged")[0],
            in.read_doubles("bodies/maximum_rate_1AU_projected")[0]);
  EXPECT_EQ(in.attribute("/", "dry_depth_source"), "scene");
  EXPECT_EQ(in.read_matrix("span/required_rate").cols, 151u);
  EXPECT_EQ(in.read_strings("bodies/verdict").size(), 1u);
}

TEST(OutgassingStage, DepthsFromThermalArtifactAndFragmentRuns) {
  const auto dir = dyntest::scratch_dir("outgassing_thermal");
  write_thermal(dir / "thermal.h5");
  auto stage = make_outgassing_stage();
  const auto path = dyntest::run_stage(*stage, scene("outgassing: {}\n"), dir,
                                       {{"thermal", dir / "thermal.h5"}});
  ArtifactReader in(path);
  EXPECT_EQ(in.attribute("/", "dry_depth_source"), "thermal");
  EXPECT_DOUBLE_EQ(in.read_doubles("bodies/dry_depth")[0], 0.2);  // the run not tied to a fragment
  EXPECT_DOUBLE_EQ(in.read_scalar("reached_depth"), 0.4);
  const double inv = in.read_doubles("bodies/inventory")[0];
  EXPECT_NEAR(inv, 0.5 * 1000 * 0.2 * in.read_doubles("bodies/surface_area")[0], 1e-6 * inv);
}

TEST(OutgassingStage, MissingDepthsAndBadShapesAreClearErrors) {
  auto stage = make_outgassing_stage();
  try {
    dyntest::run_stage(*stage, scene("outgassing: {}\n"), dyntest::scratch_dir("outgassing_missing"));
    FAIL() << "ran without any depth";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("reached_depth"), std::string::npos) << e.what();
  }
  auto s2 = make_outgassing_stage();
  auto root = ConfigNode::load_string(
      scene("outgassing: {body: {semi_major_axis: 10 m, intermediate_axis: 20 m}}\n"), "bad.yaml");
  EXPECT_THROW(dyntest::configure_scene(*s2, root), ConfigError);
}
