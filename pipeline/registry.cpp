#include "pipeline/registry.hpp"

#include <algorithm>

#include "pipeline/stage_table.hpp"  // generated from pipeline/CMakeLists.txt
#include "pipeline/runner.hpp"
#include "pipeline/sweep_table.hpp"

namespace tidalfrag::pipeline {

const std::vector<std::string>& all_stage_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, artifact] : generated::kKnownStages) out.emplace_back(name);
    return out;
  }();
  return names;
}

const std::vector<std::string>& all_artifact_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, artifact] : generated::kKnownStages) out.emplace_back(artifact);
    return out;
  }();
  return names;
}

std::vector<std::unique_ptr<Stage>> make_available_stages() {
  std::vector<std::unique_ptr<Stage>> stages;
  for (const auto factory : generated::kStageFactories) stages.push_back(factory());
  return stages;
}

std::string producer_of(const std::string& artifact) {
  for (const auto& [name, written] : generated::kKnownStages)
    if (artifact == written) return name;
  return "";
}

namespace {
// The stages of this build, made once: their descriptors are constants.
const std::vector<std::unique_ptr<Stage>>& build_stages() {
  static const std::vector<std::unique_ptr<Stage>> stages = make_available_stages();
  return stages;
}
}  // namespace

const StageDescriptor* descriptor_of_artifact(const std::string& artifact) {
  for (const auto& stage : build_stages())
    if (stage->artifact() == artifact) return &stage->descriptor();
  return nullptr;
}

std::string example_run_hint(const std::string& artifact) {
  const StageDescriptor* d = descriptor_of_artifact(artifact);
  return d && !d->example_scene.empty() ? " (e.g. tidalfrag run " + d->example_scene + ")" : "";
}

KnownSchema find_schema(const std::string& schema_name) {
  for (const auto& stage : build_stages()) {
    const StageDescriptor& d = stage->descriptor();
    if (stage->schema_name() == schema_name) return {&d.output, d.name};
    for (const ArtifactContract& side : d.side_outputs)
      if (side.schema && schema_name == side.schema->name) return {&side, d.name};
  }
  if (schema_name == kSweepTableSchema) return {&sweep_table_contract(), "sweep"};  // `tidalfrag sweep`
  return {};
}

std::vector<std::string> known_schema_names() {
  std::vector<std::string> names;
  for (const auto& stage : build_stages()) {
    names.push_back(stage->schema_name());
    for (const ArtifactContract& side : stage->descriptor().side_outputs)
      if (side.schema) names.emplace_back(side.schema->name);
  }
  names.emplace_back(kSweepTableSchema);
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<KnownCommand> stage_commands() {
  std::vector<KnownCommand> out;
  for (const auto& stage : build_stages())
    for (const StageCommand& command : stage->descriptor().commands) out.push_back({&command, stage->name()});
  return out;
}

std::string run_stage_command(const Plan& plan, const std::string& name, const StageCommandRequest& request) {
  for (const KnownCommand& known : stage_commands()) {
    if (known.command->name != name) continue;
    const PlannedStage* planned = plan.find(known.stage);
    if (!planned || !planned->stage)
      throw UsageError(plan.scene_file + " has no " + known.stage + " section: `tidalfrag " + name +
                       "` works under the scene's " + known.stage + " settings");
    return planned->stage->run_command(name, request);
  }
  throw UsageError("no stage of this build has a command '" + name + "'");
}

}  // namespace tidalfrag::pipeline
