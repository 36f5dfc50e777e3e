#pragma once
// The tail every stage test shares: run a configured stage into dir/<artifact>.h5 the
// way the pipeline does (provenance with the resolved scene, one writer, commit) and
// return the artifact's path. Test helper only.
#include <filesystem>
#include <map>
#include <string>

#include "core/artifact.hpp"
#include "core/config.hpp"
#include "core/scene.hpp"
#include "core/stage.hpp"

namespace tidalfrag::stage_testing {

inline std::filesystem::path write_stage_artifact(Stage& stage, const SceneHeader& header, const ConfigNode& root,
                                                  const std::filesystem::path& dir,
                                                  std::map<std::string, std::filesystem::path> inputs = {},
                                                  int threads = 1) {
  StageContext ctx;
  ctx.scene = &header;
  ctx.output_dir = dir;
  ctx.inputs = std::move(inputs);
  ctx.threads = threads;
  Provenance p;
  p.schema_name = stage.schema_name();
  p.resolved_scene_yaml = root.resolved_yaml();
  const auto path = dir / (stage.artifact() + ".h5");
  ArtifactWriter w(path, p);
  stage.run(ctx, w);
  w.commit();
  return path;
}

}  // namespace tidalfrag::stage_testing
