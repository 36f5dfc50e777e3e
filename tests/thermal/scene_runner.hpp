#pragma once
// Runs a scene's thermal stage without the pipeline (configure, check_all_used,
// run, commit) and returns the artifact path. Test helpers only.
#include <filesystem>
#include <string>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/scene.hpp"
#include "core/stage.hpp"
#include "tests/support/stage_artifact.hpp"
#include "tests/support/stage_names.hpp"
#include "thermal/thermal_stage.hpp"

namespace tidalfrag::thermal::test_support {

inline std::filesystem::path run_thermal_scene(ConfigNode root, const std::string& tag) {
  const auto& stages = stage_testing::program_stage_names();
  auto header = read_scene_header(root, stages);
  auto stage = make_thermal_stage();
  stage->configure(root, header);
  for (const std::string& other : stages)
    if (other != "thermal" && root.has(other)) root.mark_used(other);
  root.check_all_used();
  const auto dir = std::filesystem::path(TIDALFRAG_BINARY_DIR) / "test-out" / "thermal" / tag;
  std::filesystem::create_directories(dir);
  return tidalfrag::stage_testing::write_stage_artifact(*stage, header, root, dir);
}

inline std::filesystem::path run_scene_file(const std::string& relative, const std::string& tag) {
  return run_thermal_scene(ConfigNode::load_file(std::string(TIDALFRAG_SOURCE_DIR) + "/" + relative), tag);
}

// A scene of the thermal stage alone (`stages: [thermal]`, formation.source: fragments)
// run on the fragments of `dem`, on two threads, into dir/thermal.h5.
inline std::filesystem::path run_thermal_on_dem(ConfigNode root, const std::filesystem::path& dem,
                                                const std::filesystem::path& dir) {
  auto header = read_scene_header(root, {"thermal"});
  auto stage = make_thermal_stage();
  stage->configure(root, header);
  root.check_all_used();
  return tidalfrag::stage_testing::write_stage_artifact(*stage, header, root, dir, {{"dem", dem}}, 2);
}

}  // namespace tidalfrag::thermal::test_support
