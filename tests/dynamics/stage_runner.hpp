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

namespace dyntest {

inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::path(TIDALFRAG_BINARY_DIR) / "test_scratch" / "dynamics" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline tidalfrag::SceneHeader configure_scene(tidalfrag::Stage& stage, tidalfrag::ConfigNode& root) {
  auto header = tidalfrag::read_scene_header(root, {"aggregate", "flyby", "thermal", "drift", "outgassing"});
  for (const char* other : {"aggregate", "flyby", "thermal", "drift", "outgassing"})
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
  auto header = configure_scene(stage, root);
  tidalfrag::StageContext ctx;
  ctx.scene = &header;
  ctx.output_dir = dir;
  ctx.inputs = std::move(inputs);
  ctx.threads = threads;
  tidalfrag::Provenance p;
  p.schema_name = stage.schema_name();
  p.resolved_scene_yaml = root.resolved_yaml();
  const auto path = dir / (stage.artifact() + ".h5");
  tidalfrag::ArtifactWriter w(path, p);
  stage.run(ctx, w);
  w.commit();
  return path;
}

inline const char* kSceneHeader = R"(
name: dyn_test
stages: [drift, outgassing]
star: {mass: 1 M_sun}
orbit: {periastron_distance: 0.2559116 AU, eccentricity: 1.201134}
)";

}  // namespace dyntest
