#include "pipeline/runner.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "core/artifact.hpp"
#include "core/log.hpp"
#include "pipeline/registry.hpp"

namespace tidalfrag::pipeline {

namespace {

std::string stored_hash(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return "";
  try {
    ArtifactReader reader(path);
    return reader.has_attribute("/", "artifact_hash") ? reader.artifact_hash() : "";
  } catch (const ArtifactError&) {
    return "";  // unreadable: never trusted
  }
}

}  // namespace

std::vector<StageOutcome> run_plan(Plan& plan, const RunOptions& options) {
  for (const std::string* requested : {&options.only, &options.from}) {
    if (requested->empty()) continue;
    PlannedStage* s = plan.find(*requested);
    if (!s || !s->selected)
      throw UsageError("stage '" + *requested + "' is not among this scene's stages (" + [&] {
        std::string list;
        for (const auto& n : plan.header.stages) list += (list.empty() ? "" : ", ") + n;
        return list;
      }() + ")");
  }
  if (!options.only.empty() && !options.from.empty())
    throw UsageError("--only and --from cannot be combined");

  // Expected hash of every selected stage, in dependency order.
  std::map<std::string, std::string> expected;  // artifact name -> hash
  for (auto& s : plan.stages) {
    if (!s.selected) continue;
    std::map<std::string, std::string> inputs;
    for (const auto& in : s.inputs) inputs[in] = expected.count(in) ? expected[in] : stored_hash(plan.artifact_path(in));
    expected[s.stage->artifact()] = artifact_hash(s, inputs);
  }

  bool started_from = options.from.empty();
  std::vector<StageOutcome> outcomes;
  std::filesystem::create_directories(plan.output_dir);
  {
    std::ofstream scene_copy(plan.output_dir / "scene.resolved.yaml");
    scene_copy << "# resolved from " << plan.scene_file << " (SI units, defaults filled in)\n"
               << plan.resolved_scene_yaml << "\n";
  }
  const int threads = plan.header.threads > 0 ? plan.header.threads
                                              : std::max(1u, std::thread::hardware_concurrency());

  for (auto& s : plan.stages) {
    if (!s.selected) continue;
    const std::string name = s.stage->name();
    const std::string artifact = s.stage->artifact();
    const auto path = plan.artifact_path(artifact);
    StageOutcome outcome{name, path.string(), "", 0.0, expected[artifact]};

    bool in_scope = true;
    if (!options.only.empty()) in_scope = name == options.only;
    if (!options.from.empty()) {
      if (name == options.from) started_from = true;
      in_scope = started_from;
    }
    bool forced = options.force || (!options.only.empty() && in_scope) ||
                  (!options.from.empty() && in_scope);

    // Inputs: present and, when their producer is in this scene, up to date.
    StageContext context;
    context.scene = &plan.header;
    context.output_dir = plan.output_dir;
    context.threads = threads;
    std::map<std::string, std::string> input_hashes;
    for (const auto& in : s.inputs) {
      auto in_path = plan.artifact_path(in);
      if (in_scope && !std::filesystem::exists(in_path))
        throw UsageError("stage '" + name + "' needs " + in_path.string() + " (written by stage '" +
                         producer_of(in) + "'), which does not exist; run the scene without --only first");
      std::string h = stored_hash(in_path);
      if (in_scope && expected.count(in) && h != expected[in])
        throw UsageError("stage '" + name + "' needs " + in_path.string() + ", which is stale (the scene or the code " +
                         "changed since it was written); rerun with --from " + producer_of(in));
      input_hashes[in] = h;
      context.inputs[in] = in_path;
    }

    if (!in_scope) {
      outcome.status = "skipped";
      outcomes.push_back(outcome);
      continue;
    }
    if (!forced && stored_hash(path) == expected[artifact]) {
      outcome.status = "reused";
      log::info("stage " + name + ": up to date, reusing " + path.string());
      outcomes.push_back(outcome);
      continue;
    }
    if (options.dry_run) {
      outcome.status = "would run";
      outcomes.push_back(outcome);
      continue;
    }

    log::info("stage " + name + ": running -> " + path.string());
    Provenance provenance;
    provenance.schema_name = s.stage->schema_name();
    provenance.schema_version = s.stage->schema_version();
    provenance.resolved_scene_yaml = plan.resolved_scene_yaml;
    provenance.config_hash = s.config_hash;
    provenance.input_hashes = input_hashes;
    provenance.artifact_hash = artifact_hash(s, input_hashes);
    auto start = std::chrono::steady_clock::now();
    {
      ArtifactWriter writer(path, provenance);
      writer.set_attribute("/", "stage_config", s.config_yaml);
      s.stage->run(context, writer);
      writer.commit();
    }
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outcome.status = "ran";
    outcome.hash = provenance.artifact_hash;
    expected[artifact] = provenance.artifact_hash;
    log::info("stage " + name + ": done in " + format_duration(outcome.seconds));
    outcomes.push_back(outcome);
  }
  return outcomes;
}

}  // namespace tidalfrag::pipeline
