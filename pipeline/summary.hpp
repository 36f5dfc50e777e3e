#pragma once
// Human-readable summaries of artifacts: `tidalfrag info FILE`, the end-of-run
// summary and the Markdown report.
#include <filesystem>
#include <string>

namespace tidalfrag::pipeline {

// Provenance and every dataset (shape, units; values when small).
std::string describe_artifact(const std::filesystem::path& path);

// A few lines of physics from one artifact (fragments, ice depths, speeds, verdict),
// read through the contract in docs/artifacts.md. Empty if the artifact is unknown.
std::string physics_summary(const std::filesystem::path& path);

}  // namespace tidalfrag::pipeline
