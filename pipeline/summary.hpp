#pragma once
// Human-readable summaries of artifacts: `tidalfrag info FILE`, the end-of-run
// summary and the Markdown report.
#include <filesystem>
#include <string>
#include <vector>

#include "core/artifact.hpp"
#include "core/json.hpp"

namespace tidalfrag::pipeline {

// Provenance and every dataset (shape, units; values when small).
std::string describe_artifact(const std::filesystem::path& path);

// The same as JSON (`tidalfrag info --json`, summary.json): "path", "attributes" (strings
// as strings, numbers as {"value", "units"}), "summary" (the physics_summary lines) and,
// with `with_datasets`, "datasets" (name, shape, units, description; values when small).
// Without `with_scene` the bulky `resolved_scene` and `stage_config` texts are left out.
Json artifact_json(const std::filesystem::path& path, bool with_datasets, bool with_scene = true);

// A few lines of physics from one artifact (fragments, ice depths, speeds, verdict),
// read through the contract in docs/artifacts.md. Empty if the artifact is unknown.
std::string physics_summary(const std::filesystem::path& path);

// The warnings the stage logged while it made this artifact (its root attribute
// `warnings`, a line each); empty for an artifact written before they were kept.
std::vector<std::string> artifact_warnings(const ArtifactReader& reader);

}  // namespace tidalfrag::pipeline
