// Which checkpoint a flyby resumes (dem/flyby/flyby_checkpoint.hpp): only its own run's, and
// only its own build's unless asked (`tidalfrag run --resume-across-builds`); the builds
// that ran the segments are carried on.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/config.hpp"
#include "dem/flyby/flyby_checkpoint.hpp"
#include "dem/engine/material.hpp"
#include "dem/scene/engine_sections.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tidalfrag;
using namespace tidalfrag::dem;

// Two touching spheres: the smallest state a checkpoint holds.
Simulation two_spheres() {
  ParticleArrays p;
  p.add_sphere(0.0, 0.0, 0.0, 1.0, 4000.0);
  p.add_sphere(1.99, 0.0, 0.0, 1.0, 4000.0);
  auto node = ConfigNode::load_string("{preset: phi35, expected_max_speed: 0.05}\n", "m.yaml");
  SimulationOptions o;
  o.effects = {DemEffect::friction};
  o.threads = 1;
  return Simulation(std::move(p), read_material(node), o);
}

fs::path written_checkpoint(const std::string& name, const CheckpointKey& key, const RunRecord& rec) {
  const fs::path dir = fs::temp_directory_path() / ("tidalfrag_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = checkpoint_file(dir);
  Simulation sim = two_spheres();
  sim.step();
  write_checkpoint(sim, rec, key, file, 12.5);
  return file;
}

TEST(FlybyCheckpoint, ResumesOnlyItsOwnBuildUnlessAskedAndListsTheBuilds) {
  RunRecord rec;
  rec.exposure = {1.0, 2.0};
  const fs::path file = written_checkpoint("checkpoint_builds", {"run-A", "0.9+aaaa"}, rec);
  std::uint64_t steps = 0;

  // The same run and build: resumed, with the one build that ran it so far.
  auto same = read_checkpoint_record(file, {"run-A", "0.9+aaaa"}, false, &steps);
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(steps, 1u);
  EXPECT_EQ(same->builds, std::vector<std::string>{"0.9+aaaa"});
  EXPECT_EQ(same->earlier_segments, 1);
  EXPECT_DOUBLE_EQ(same->earlier_wall_time, 12.5);
  EXPECT_EQ(builds_with(*same, "0.9+aaaa"), std::vector<std::string>{"0.9+aaaa"});

  // Another build: refused by default, accepted when asked, and both builds recorded.
  EXPECT_FALSE(read_checkpoint_record(file, {"run-A", "0.9+bbbb"}, false, &steps).has_value());
  auto across = read_checkpoint_record(file, {"run-A", "0.9+bbbb"}, true, &steps);
  ASSERT_TRUE(across.has_value());
  EXPECT_EQ(builds_with(*across, "0.9+bbbb"), (std::vector<std::string>{"0.9+aaaa", "0.9+bbbb"}));

  // Another run is never resumed, whatever the build.
  EXPECT_FALSE(read_checkpoint_record(file, {"run-B", "0.9+aaaa"}, false, &steps).has_value());
  EXPECT_FALSE(read_checkpoint_record(file, {"run-B", "0.9+bbbb"}, true, &steps).has_value());
}

TEST(FlybyCheckpoint, ABuildIsListedOncePerStretchOfSegments) {
  RunRecord rec;
  rec.exposure = {1.0, 2.0};
  rec.builds = {"0.9+aaaa", "0.9+bbbb"};
  rec.earlier_segments = 3;
  const fs::path file = written_checkpoint("checkpoint_stretch", {"run-A", "0.9+bbbb"}, rec);
  std::uint64_t steps = 0;
  auto back = read_checkpoint_record(file, {"run-A", "0.9+bbbb"}, false, &steps);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->builds, (std::vector<std::string>{"0.9+aaaa", "0.9+bbbb"}));
  EXPECT_EQ(back->earlier_segments, 4);
  // Back to the first build later: a new stretch.
  EXPECT_EQ(builds_with(*back, "0.9+aaaa"), (std::vector<std::string>{"0.9+aaaa", "0.9+bbbb", "0.9+aaaa"}));
}

// A checkpoint this run does not continue is kept beside it under its keys, never
// overwritten, and comes back when a run of its settings starts.
TEST(FlybyCheckpoint, AnotherRunsCheckpointIsKeptAndComesBackForItsSettings) {
  RunRecord rec;
  rec.exposure = {1.0, 2.0};
  const fs::path file = written_checkpoint("checkpoint_aside", {"run-A", "0.9+aaaa"}, rec);
  const fs::path dir = file.parent_path();
  std::uint64_t steps = 0;

  keep_checkpoint_aside(file);  // run B starts afresh
  EXPECT_FALSE(fs::exists(file));
  std::vector<fs::path> kept;
  for (const auto& e : fs::directory_iterator(dir)) kept.push_back(e.path());
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].extension(), ".h5");

  // Run B's own checkpoint now sits at the name; a second set-aside of A is never lost.
  written_checkpoint("checkpoint_aside_b", {"run-B", "0.9+aaaa"}, rec);
  fs::copy_file(checkpoint_file(fs::temp_directory_path() / "tidalfrag_checkpoint_aside_b"), file);
  EXPECT_FALSE(restore_checkpoint(file, {"run-A", "0.9+aaaa"}, false)) << "the name is taken";
  keep_checkpoint_aside(file);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);

  // Another build's checkpoint of run A comes back only when asked across builds.
  EXPECT_FALSE(restore_checkpoint(file, {"run-A", "0.9+bbbb"}, false));
  EXPECT_FALSE(restore_checkpoint(file, {"run-C", "0.9+aaaa"}, true));
  // Run A again: its checkpoint is back and resumes.
  ASSERT_TRUE(restore_checkpoint(file, {"run-A", "0.9+aaaa"}, false));
  EXPECT_TRUE(read_checkpoint_record(file, {"run-A", "0.9+aaaa"}, false, &steps).has_value());
  // Earlier versions keyed a run by other text: that key is accepted too.
  EXPECT_TRUE(read_checkpoint_record(file, {"run-new", "0.9+aaaa", "run-A"}, false, &steps).has_value());
  EXPECT_FALSE(read_checkpoint_record(file, {"run-new", "0.9+aaaa", "run-old"}, false, &steps).has_value());
}

}  // namespace
