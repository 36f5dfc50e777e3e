#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  EXPECT_EQ(points[0].name, "base__periastron_distance=3.5e8_m__x=1");
  tidalfrag::ConfigNode node = tidalfrag::ConfigNode::load_file(points[5].scene_file);
  EXPECT_EQ(node.child("orbit").string("periastron_distance"), "6e8 m");
  EXPECT_EQ(node.child("thermal").integer("x"), 2);
  EXPECT_EQ(node.string("output_dir"), (dir / "out" / points[5].name).string());
  std::ofstream(dir / "bad.yaml") << "base: nothere.yaml\ngrid: {a: [1]}\n";
  EXPECT_THROW(expand_sweep((dir / "bad.yaml").string()), tidalfrag::ConfigError);
}
