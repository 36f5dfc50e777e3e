#pragma once
// The stage registry: every stage this build knows, in dependency order, from the one
// list in pipeline/CMakeLists.txt (TIDALFRAG_STAGES).
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/stage.hpp"
#include "pipeline/plan.hpp"

namespace tidalfrag::pipeline {

// All stage names the scene format knows, built or not, in dependency order.
const std::vector<std::string>& all_stage_names();

// Their artifacts ("aggregate", "dem", ...), in the same order.
const std::vector<std::string>& all_artifact_names();

// Fresh instances of the stages compiled into this build, in dependency order.
std::vector<std::unique_ptr<Stage>> make_available_stages();

// The stage that writes artifact `artifact` ("dem" -> "flyby"), empty if none.
std::string producer_of(const std::string& artifact);

// The descriptor of this build's stage that writes artifact `artifact`; null if none.
const StageDescriptor* descriptor_of_artifact(const std::string& artifact);

// " (e.g. tidalfrag run SCENE)" with the scene that builds `artifact` on its own, when its
// stage names one (StageDescriptor::example_scene); else empty.
std::string example_run_hint(const std::string& artifact);

// A file's contract by its schema name, from the descriptors of this build's stages
// (their artifacts and the files they write beside them), and the stage that writes
// it; null when no stage of this build writes that schema.
struct KnownSchema {
  const ArtifactContract* contract = nullptr;
  std::string producer;  // stage name
};
KnownSchema find_schema(const std::string& schema_name);
// Every schema name this build reads, sorted.
std::vector<std::string> known_schema_names();

// The stages' own commands (StageDescriptor::commands), each with its stage's name.
struct KnownCommand {
  const StageCommand* command = nullptr;
  std::string stage;
};
std::vector<KnownCommand> stage_commands();

// Runs stage command `name` on `plan`'s configured stage that declares it; returns what
// it prints. UsageError when the scene has no section for that stage.
std::string run_stage_command(const Plan& plan, const std::string& name, const StageCommandRequest& request);

}  // namespace tidalfrag::pipeline
