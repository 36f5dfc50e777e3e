#pragma once
// Runs one dynamics stage on a scene string the way the pipeline does (configure,
// check_all_used, run, commit), for tests.
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/scene.hpp"
#include "core/stage.hpp"
#include "tests/support/stage_artifact.hpp"
#include "tests/support/stage_names.hpp"

namespace dyntest {

inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::path(TIDALFRAG_BINARY_DIR) / "test_scratch" / "dynamics" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline tidalfrag::SceneHeader configure_scene(tidalfrag::Stage& stage, tidalfrag::ConfigNode& root) {
  const auto& stages = tidalfrag::stage_testing::program_stage_names();
  auto header = tidalfrag::read_scene_header(root, stages);
  for (const std::string& other : stages)
    if (root.has(other) && stage.name() != other) root.mark_used(other);
  stage.configure(root, header);
  root.check_all_used();
  return header;
}

// Returns the path of the committed artifact.
inline std::filesystem::path run_stage(tidalfrag::Stage& stage, const std::string& yaml,
                                       const std::filesystem::path& dir,
                                       std::map<std::string, std::filesystem::path> inputs = {},
                                       int threads = 1) {
  auto root = tidalfrag::ConfigNode::load_string(yaml, "test_scene.yaml");
  const auto header = configure_scene(stage, root);
  return tidalfrag::stage_testing::write_stage_artifact(stage, header, root, dir, std::move(inputs), threads);
}

inline const char* kSceneHeader = R"(
name: dyn_test
stages: [drift, outgassing]
star: {mass: 1 M_sun}
orbit: {periastron_distance: 0.2559116 AU, eccentricity: 1.201134}
)";

}  // namespace dyntest
