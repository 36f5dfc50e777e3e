// Per-fragment exposure from dem.h5 (`exposure: fragment`): a fragment whose surface is
// the parent's original surface has been illuminated since formation.start_time and
// must keep the parent's formation heating (Figure 3a), while a surface the flyby
// opened at periastron starts then (Figure 3b). Both are checked against the paper's
// depths (one-figure tolerance, figure3_runs.hpp) and against the Figure 3 scenes of
// configs/ run through the same stage.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "figure3_runs.hpp"
#include "scene_runner.hpp"

using namespace tidalfrag;
using namespace tidalfrag::thermal;
using namespace tidalfrag::thermal::test_support;

namespace {

namespace fs = std::filesystem;
constexpr double day = constants::day;
constexpr double hour = constants::hour;
constexpr double flyby_start = -2.9 * hour;  // the default 1% tidal onset for d_p = 3.5e8 m

enum class Marking { column, start_attribute };

// Two escaping fragments on the Figure 3 orbit: row 0 shows the parent's original
// surface (first seen on a surface at the flyby start), row 1 was exposed at periastron.
fs::path write_dem(const std::string& tag, Marking marking) {
  const fs::path dir = fs::path(TIDALFRAG_BINARY_DIR) / "test-out" / "thermal" / tag;
  fs::create_directories(dir);
  const fs::path dem = dir / "dem.h5";
  Provenance p;
  p.schema_name = "tidalfrag.dem";
  ArtifactWriter w(dem, p);
  w.write("fragments/mass", std::vector<double>{5e8, 2e8}, "kg", "test data");
  w.write("fragments/count", std::vector<std::int64_t>{40, 16}, "1", "test data");  // both fragments under the 2-sphere rule
  w.write("fragments/escaping", std::vector<std::int64_t>{1, 1}, "1", "test data");
  w.write("fragments/periastron_distance", std::vector<double>{3.5e8, 3.5e8}, "m", "test data");
  w.write("fragments/eccentricity", std::vector<double>{1.0, 1.0}, "1", "test data");
  w.write("fragments/exposure_time", std::vector<double>{flyby_start, 0.0}, "s", "test data");
  if (marking == Marking::column)
    w.write("fragments/parent_surface", std::vector<std::int64_t>{1, 0}, "1", "test data");
  else
    w.set_attribute("/", "start_time", flyby_start, "1");
  w.commit();
  return dem;
}

// The Figure 3 material, grid and solver (configs/fig3a_parent.yaml), one run per fragment.
// `extra`: more thermal keys (indented by two), with the effects they need.
fs::path run_fragments(const std::string& tag, const fs::path& dem, const std::string& effects = "[]",
                       const std::string& extra = "") {
  auto root = ConfigNode::load_string(std::string(R"(
name: fragment_exposure
stages: [thermal]
star: {mass: 0.5 M_sun}
orbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}
thermal:
  effects: )") + effects + R"(
  material: {albedo: 0.01, emissivity: 0.95, conductivity: 0.001 W/m/K, density: 1000 kg/m^3, heat_capacity: 550 J/kg/K}
  illumination: 1
  grid: {depth: 20 m, first_cell: 1e-5 m, growth: 1.05}
  solver: {rtol: 1e-6, atol: 1e-6 K}
  species: {H2O: 144 K, CO2: 80 K, CO: 28 K, silicate_melt: 1600 K}
  output: {samples: 200}
  formation:
    source: fragments
    fragments: {escaping_only: true, minimum_mass: 1e6 kg, max_count: 4}
    exposure: fragment
    start_time: -153000 d
    end_time: 110000 d
    initial_temperature: 20 K
)" + extra, tag + ".yaml");
  return run_thermal_on_dem(root, dem, dem.parent_path());
}

double h2o(const ArtifactReader& r, const std::string& run) {
  const auto names = r.read_strings(run + "/species_names");
  const auto depth = r.read_doubles(run + "/deepest_front_depth");
  for (std::size_t s = 0; s < names.size(); ++s)
    if (names[s] == "H2O") return depth[s];
  ADD_FAILURE() << "no H2O in " << run;
  return 0.0;
}

void expect_figure3_split(const fs::path& thermal) {
  ArtifactReader r(thermal, "tidalfrag.thermal");
  ASSERT_EQ(r.list("formation").size(), 2u);
  // The parent's surface starts with the scene, 153,000 d before periastron ...
  EXPECT_EQ(r.attribute_double("formation/run_000", "start_time"), -153000 * day);
  // ... the fresh one at its exposure, periastron.
  EXPECT_EQ(r.attribute_double("formation/run_001", "start_time"), 0.0);
  const double parent = h2o(r, "formation/run_000");
  const double fresh = h2o(r, "formation/run_001");
  // The paper's Figure 3a (~0.2 m) and 3b (~0.1 m).
  EXPECT_NEAR(parent, 0.2, one_figure_tolerance(0.2)) << "parent surface: H2O dry to " << parent << " m";
  EXPECT_NEAR(fresh, 0.1, one_figure_tolerance(0.1)) << "fresh surface: H2O dry to " << fresh << " m";
  // And the Figure 3 scenes' own numbers (they start at 10 K (3a) and 20 K (3b); this stage
  // starts both at 20 K, which 153,000 d of approach make irrelevant for the parent).
  EXPECT_NEAR(parent, fig3a().deepest_of("H2O"), 0.01 * fig3a().deepest_of("H2O"));
  EXPECT_NEAR(fresh, fig3b().deepest_of("H2O"), 0.02 * fig3b().deepest_of("H2O"));
  EXPECT_GT(parent - fresh, 0.05) << "the 3a/3b distinction survives per fragment";
}

}  // namespace

TEST(FragmentExposure, ParentSurfaceColumnKeepsFormationHeating) {
  expect_figure3_split(run_fragments("exposure_column", write_dem("exposure_column", Marking::column)));
}

TEST(FragmentExposure, OlderDemJudgedByFlybyStartTime) {
  // A dem.h5 without fragments/parent_surface: exposure_time <= the flyby start_time.
  expect_figure3_split(
      run_fragments("exposure_attribute", write_dem("exposure_attribute", Marking::start_attribute)));
}

// Effect ice_retreat per fragment: the parent's surface loses its water ice from the
// start of formation, the fresh surface only from periastron, so the parent's table ends
// deeper; each run starts its table at the surface.
TEST(FragmentExposure, IceTablesPerFragmentFollowTheirExposure) {
  const auto thermal = run_fragments("exposure_ice", write_dem("exposure_ice", Marking::column), "[ice_retreat]",
                                     "  ice_retreat: {species: [H2O], ice_mass_fraction: 0.5}\n");
  ArtifactReader r(thermal, "tidalfrag.thermal");
  ASSERT_EQ(r.list("formation").size(), 2u);
  const Matrix parent = r.read_matrix("formation/run_000/ice/table_depth");
  const Matrix fresh = r.read_matrix("formation/run_001/ice/table_depth");
  EXPECT_EQ(r.read_doubles("formation/run_000/ice/initial_table_depth")[0], 0.0);
  EXPECT_EQ(r.read_doubles("formation/run_001/ice/initial_table_depth")[0], 0.0);
  const double z_parent = parent(parent.rows - 1, 0), z_fresh = fresh(fresh.rows - 1, 0);
  EXPECT_GT(z_fresh, 0.0);
  EXPECT_GT(z_parent, z_fresh) << "parent " << z_parent << " m, fresh " << z_fresh << " m";
  // Receding ice is shallower than the isotherm the same run reports.
  EXPECT_LT(z_parent, h2o(r, "formation/run_000"));
}
