#pragma once
// Runs a plan: stages in dependency order, reusing artifacts whose stored hash
// matches, writing new ones atomically.
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/plan.hpp"

namespace tidalfrag::pipeline {

// A problem with what the user asked for (missing or stale input, unknown stage):
// the command line exits with 2.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

struct RunOptions {
  std::string only;   // run just this stage from the artifacts on disk
  std::string from;   // run this stage and every selected stage after it
  bool force = false; // ignore the cache
  bool dry_run = false;
  bool resume_across_builds = false;  // see StageContext
  // A sweep's other points' folders: a stage whose artifact one of them already holds
  // with this very cache key takes it (linked, pipeline/shared_artifact.hpp) instead of
  // running, so points that differ only downstream share their upstream stages.
  std::vector<std::filesystem::path> shared_folders;
};

struct StageOutcome {
  std::string stage;
  std::string artifact_path;
  std::string status;  // "ran", "reused", "shared" (from another sweep point), "skipped", "would run", "would share"
  double seconds = 0.0;
  std::string hash;
};

// Takes the output-directory lock (OutputLock) for the whole run; a second run into
// the same directory throws UsageError at once.
std::vector<StageOutcome> run_plan(Plan& plan, const RunOptions& options);

// Each selected stage's artifact (by artifact name) as the cache sees it now, without
// running anything: "current" (it carries the key this scene and its inputs on disk
// give), "stale" (another key: the scene, an input or the code changed) or "missing".
std::map<std::string, std::string> artifact_states(const Plan& plan);

// An exclusive advisory lock, flock(2) on <output_dir>/.tidalfrag.lock, held from
// construction to destruction; the holder's PID is written into the file. A second
// lock on the same directory (another process, or another OutputLock here) throws
// UsageError naming that PID. The kernel drops the lock when the holder dies, so a
// killed run never leaves a stale lock. (docs/artifacts.md "Faults")
class OutputLock {
 public:
  explicit OutputLock(const std::filesystem::path& output_dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  static std::filesystem::path lock_path(const std::filesystem::path& output_dir);

 private:
  int fd_ = -1;
};

// Checks that `path` is an artifact this build can read (`tidalfrag info`): a tidalfrag
// file whose schema name and version are one a stage (or the flyby checkpoints)
// writes (its whole-file checksum already checked on open), holding the datasets the
// next stages read from it, every dataset readable. Throws ArtifactError naming the file, what was found
// and what is expected.
void verify_artifact(const std::filesystem::path& path);

// Refuses (UsageError: exit 2, with the estimate, the budget and the keys to change) a
// stage whose estimate is above the scene's memory or CPU-time budget (docs/limits.md
// "Resource estimates"); logs the estimate otherwise.
void enforce_budgets(const Plan& plan, const std::string& stage_name, const ResourceEstimate& estimate, int threads);

// For `validate`: every selected stage whose inputs are all existing external artifacts
// (inputs: {aggregate: ...}) is checked now as it would be before its run: the inputs'
// content, the stage's own checks against them (e.g. the flyby's time step against the
// pile's contact time) and the budgets. Returns how many stages were checked.
int check_stages_on_existing_inputs(const Plan& plan);

}  // namespace tidalfrag::pipeline
