#pragma once
// Runs a plan: stages in dependency order, reusing artifacts whose stored hash
// matches, writing new ones atomically.
#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/plan.hpp"

namespace tidalfrag::pipeline {

// A problem with what the user asked for (missing or stale input, unknown stage):
// the command line exits with 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::string only;   // run just this stage from the artifacts on disk
  std::string from;   // run this stage and every selected stage after it
  bool force = false; // ignore the cache
  bool dry_run = false;
};

struct StageOutcome {
  std::string stage;
  std::string artifact_path;
  std::string status;  // "ran", "reused", "skipped"
  double seconds = 0.0;
  std::string hash;
};

std::vector<StageOutcome> run_plan(Plan& plan, const RunOptions& options);

}  // namespace tidalfrag::pipeline
