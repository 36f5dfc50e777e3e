#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/config.hpp"
#include "pipeline/sweep.hpp"

using namespace tidalfrag::pipeline;
namespace fs = std::filesystem;

TEST(Sweep, ExpandsTheCartesianProduct) {
  fs::path dir = fs::temp_directory_path() / ("tidalfrag_sweep_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "base.yaml") << "name: base\nstages: [thermal]\nstar: {mass: 0.5 M_sun}\n"
                                      "orbit: {periastron_distance: 3.5e8 m}\nthermal: {x: 1}\n";
  std::ofstream(dir / "sweep.yaml") << "base: base.yaml\noutput_dir: " << (dir / "out").string()
                                    << "\ngrid:\n  orbit.periastron_distance: [3.5e8 m, 4.5e8 m, 6e8 m]\n"
                                       "  thermal.x: [1, 2]\n";
  auto points = expand_sweep((dir / "sweep.yaml").string());
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].name, "base__orbit.periastron_distance=3.5e8_m__thermal.x=1");
  tidalfrag::ConfigNode node = tidalfrag::ConfigNode::load_file(points[5].scene_file);
  EXPECT_EQ(node.child("orbit").string("periastron_distance"), "6e8 m");
  EXPECT_EQ(node.child("thermal").integer("x"), 2);
  EXPECT_EQ(node.string("output_dir"), (dir / "out" / points[5].name).string());
  std::ofstream(dir / "bad.yaml") << "base: nothere.yaml\ngrid: {a: [1]}\n";
  EXPECT_THROW(expand_sweep((dir / "bad.yaml").string()), tidalfrag::ConfigError);
}

namespace {

// A base scene and a sweep over `grid` (YAML text) in a fresh folder; returns the sweep file.
fs::path sweep_with_grid(const std::string& tag, const std::string& grid, const std::string& extra = "") {
  const fs::path dir = fs::temp_directory_path() / ("tidalfrag_sweep_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "base.yaml") << "name: base\nstages: [thermal]\nstar: {mass: 0.5 M_sun}\n"
                                      "orbit: {periastron_distance: 3.5e8 m}\n";
  std::ofstream(dir / "sweep.yaml") << "base: base.yaml\noutput_dir: " << (dir / "out").string() << "\n"
                                    << extra << "grid:\n" << grid;
  return dir / "sweep.yaml";
}

std::string refusal(const fs::path& sweep) {
  try {
    expand_sweep(sweep.string());
  } catch (const tidalfrag::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Issue 32 item 7: values that lose characters in a name no longer give one name.
TEST(Sweep, PointNamesAreUniqueWhateverTheValues) {
  const fs::path sweep = sweep_with_grid("unique", "  thermal.output.depths: [[0 m, 1 m], 5 m, \"0\", \"0/m\", \"0,m\"]\n"
                                                   "  orbit.eccentricity: [1, 0.9]\n");
  const auto points = expand_sweep(sweep.string());
  ASSERT_EQ(points.size(), 10u);
  std::set<std::string> names, files;
  for (const auto& p : points) {
    EXPECT_TRUE(names.insert(p.name).second) << "repeated name " << p.name;
    EXPECT_TRUE(files.insert(p.scene_file).second);
    EXPECT_TRUE(fs::is_regular_file(p.scene_file)) << p.scene_file;
    EXPECT_LE(p.name.size(), 200u);
  }
  EXPECT_EQ(points[1].name, "base__thermal.output.depths=5_m__orbit.eccentricity=1");
  EXPECT_EQ(points[0].name.find("thermal.output.depths=list-"), 6u) << points[0].name;
}

TEST(Sweep, ACollisionIsAnErrorBeforeAnySceneIsWritten) {
  const fs::path sweep = sweep_with_grid("collide", "  seed: [1, 2]\n  thermal.x: [0 m, 0_m]\n");
  const std::string message = refusal(sweep);
  EXPECT_NE(message.find("sweep.yaml:5"), std::string::npos) << message;  // the thermal.x line
  EXPECT_NE(message.find("both be named"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(sweep.parent_path() / "out")) << "scenes written before the refusal";
}

TEST(Sweep, NameAndOutputDirAreNotGridKeys) {
  for (const std::string key : {"name", "output_dir"}) {
    const fs::path sweep = sweep_with_grid("reserved", "  seed: [1]\n  " + key + ": [a, b]\n");
    const std::string message = refusal(sweep);
    EXPECT_NE(message.find("sweep.yaml:5"), std::string::npos) << message;
    EXPECT_NE(message.find("grid." + key), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(sweep.parent_path() / "out"));
  }
  EXPECT_NE(refusal(sweep_with_grid("empty", "  seed: []\n")).find("empty list"), std::string::npos);
}

TEST(Sweep, TheGridSizeIsBoundedByABudget) {
  // 200^3 = 8e6 points: refused at the grid line, naming the budget's key, at once.
  std::string values = "[";
  for (int i = 0; i < 200; ++i) values += (i ? ", " : "") + std::to_string(i);
  values += "]";
  const fs::path sweep = sweep_with_grid("budget", "  seed: " + values + "\n  thermal.x: " + values +
                                                       "\n  thermal.y: " + values + "\n");
  const std::string message = refusal(sweep);
  EXPECT_NE(message.find("sweep.yaml:4"), std::string::npos) << message;
  EXPECT_NE(message.find("8e+06 points"), std::string::npos) << message;
  EXPECT_NE(message.find("max_points"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(sweep.parent_path() / "out"));
  // The budget is the sweep file's to raise or lower.
  const fs::path small = sweep_with_grid("budget_small", "  seed: [1, 2, 3]\n", "max_points: 2\n");
  EXPECT_NE(refusal(small).find("above the budget of 2"), std::string::npos) << refusal(small);
}

// Issue 32 item 10: a sweep's errors are ConfigErrors at the file and line the user
// wrote (exit 2), found before any point runs.
TEST(Sweep, ABaseThatIsASweepOrNamesNoStagesIsRefusedAtItsLine) {
  const fs::path sweep = sweep_with_grid("nested", "  orbit.eccentricity: [1]\n");
  const fs::path dir = sweep.parent_path();
  std::ofstream(dir / "outer.yaml") << "base: sweep.yaml\noutput_dir: " << (dir / "o").string()
                                    << "\ngrid:\n  seed: [1, 2]\n";
  std::string what = refusal(dir / "outer.yaml");
  EXPECT_NE(what.find("outer.yaml:1:7: key 'base': 'sweep.yaml' is a sweep file"), std::string::npos) << what;

  std::ofstream(dir / "nostages.yaml") << "name: bare\nstar: {mass: 0.5 M_sun}\n";
  std::ofstream(dir / "on_bare.yaml") << "base: nostages.yaml\ngrid:\n  seed: [1]\n";
  what = refusal(dir / "on_bare.yaml");
  EXPECT_NE(what.find("nostages.yaml:1:7: key 'stages': is required"), std::string::npos) << what;
}

TEST(Sweep, EveryPointIsCheckedBeforeAnyRuns) {
  const fs::path dir = fs::temp_directory_path() / ("tidalfrag_sweep_badvalue_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A complete thermal scene, so only the swept value can be at fault.
  std::ofstream(dir / "base.yaml")
      << "name: base\nstages: [thermal]\noutput_dir: " << (dir / "b").string()
      << "\nstar: {mass: 0.5 M_sun}\norbit: {periastron_distance: 3.5e8 m, eccentricity: 1.0}\n"
         "thermal:\n  material: {albedo: 0.01, emissivity: 0.95, conductivity: 0.001 W/m/K, density: 1000 kg/m^3,"
         " heat_capacity: 550 J/kg/K}\n  grid: {depth: 5 m, first_cell: 1e-4 m, growth: 1.1}\n"
         "  species: {H2O: 144 K}\n  formation: {start_time: -10 d, end_time: 10 d, initial_temperature: 10 K}\n";
  std::ofstream(dir / "sweep.yaml") << "base: base.yaml\noutput_dir: " << (dir / "out").string()
                                    << "\ngrid:\n  orbit.periastron_distance: [3.5e8 m, banana]\n";
  const fs::path sweep = dir / "sweep.yaml";
  const std::vector<SweepPoint> points = expand_sweep(sweep.string());
  ASSERT_NO_THROW(load_sweep_point(points[0])) << "the base scene of this test must be valid";
  ASSERT_EQ(points.size(), 2u);
  try {
    check_sweep_points(points);
    FAIL() << "a point with a value that is not a length passed";
  } catch (const tidalfrag::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sweep.yaml:4:3: key 'grid.orbit.periastron_distance': point "
                        "base__orbit.periastron_distance=banana"),
              std::string::npos)
        << what;
  }
}
