#include "pipeline/runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "core/artifact.hpp"
#include "core/constants.hpp"
#include "core/interrupt.hpp"
#include "core/log.hpp"
#include "core/number_format.hpp"
#include "core/safe_file.hpp"
#include "pipeline/content_checks.hpp"
#include "pipeline/output_folder.hpp"
#include "pipeline/registry.hpp"
#include "pipeline/run_log.hpp"
#include "pipeline/shared_artifact.hpp"
#include "pipeline/thread_policy.hpp"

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

// What an input is, for the cache key of the stage that reads it: the label it carries
// (its artifact_hash) and its bytes (ArtifactReader::content_id, the checksum over the
// whole file). A file rewritten by another program with its attributes copied has other
// bytes, so every stage reading it reruns.
std::string input_identity(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return "";
  try {
    ArtifactReader reader(path);
    return (reader.has_attribute("/", "artifact_hash") ? reader.artifact_hash() : std::string("-")) + "@" +
           reader.content_id();
  } catch (const ArtifactError&) {
    return "";
  }
}

// Creates the output directory; a path that cannot be a directory (a parent is a
// regular file, no permission, read-only file system) is the user's input to fix.
void create_output_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("cannot create output directory " + dir.string() + ": " +
                     (ec ? ec.message() : std::string("a file of that name exists")) +
                     "; choose another output_dir in the scene or --out");
}

// scene.resolved.yaml, replaced atomically like the artifacts (a fresh temporary, never
// through a link): a full disk leaves the previous copy in place. Written once an
// artifact of this run is committed, so a run that fails before leaves the old one.
void write_resolved_scene(const Plan& plan) {
  replace_file_atomically(plan.output_dir / "scene.resolved.yaml",
                          "# resolved from " + plan.scene_file + " (SI units, defaults filled in)\n" +
                              plan.resolved_scene_yaml + "\n");
  record_output_folder(plan);  // whose results these are (scene.owner, overrides.txt)
}

// Temporaries of killed runs: only those this program recorded (core/safe_file.hpp).
void report_removed_leftovers(TemporaryRecord& record, const std::filesystem::path& output_dir) {
  const std::size_t removed = record.remove_leftovers();
  if (removed > 0)
    log::info("removed " + std::to_string(removed) + " temporary file(s) left by a killed run in " +
              output_dir.string());
}

double memory_budget(const SceneHeader& header) {
  if (header.memory_limit > 0) return header.memory_limit;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? 0.8 * static_cast<double>(pages) * static_cast<double>(page) : 1e300;
}

std::string format_bytes(double bytes) {
  char buf[64];
  if (bytes >= 1073741824.0) std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / 1073741824.0);
  else std::snprintf(buf, sizeof buf, "%.0f MiB", bytes / 1048576.0);
  return buf;
}

}  // namespace

std::filesystem::path OutputLock::lock_path(const std::filesystem::path& output_dir) {
  return output_dir / ".tidalfrag.lock";
}

OutputLock::OutputLock(const std::filesystem::path& output_dir) {
  const auto path = lock_path(output_dir);
  // O_NOFOLLOW: a symlink planted at the lock's name is refused, never written through;
  // no O_TRUNC: an existing file keeps its bytes except the PID field.
  fd_ = open_file_of_own(path, O_RDWR, "lock file");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    char buf[32] = {};
    ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    for (ssize_t i = 0; i < n && std::isdigit(static_cast<unsigned char>(buf[i])); ++i) holder += buf[i];
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw UsageError("output directory " + output_dir.string() + " is in use by another tidalfrag run" +
                       (holder.empty() ? std::string() : " (pid " + holder + ")") + ", which holds " + path.string() +
                       "; wait for it to finish or write elsewhere with --out");
    throw UsageError("cannot lock " + path.string() + ": " + std::strerror(err));
  }
  // Who holds it, for the message above; the lock itself is the flock, not this text.
  // A fixed-width field at the start, padded with spaces: nothing is truncated.
  std::string pid = std::to_string(::getpid());
  pid.resize(11, ' ');
  pid += "\n";
  ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
  (void)written;
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock; the file stays (removing it would race)
}

void verify_artifact(const std::filesystem::path& path) {
  ArtifactReader reader(path);
  if (!reader.has_attribute("/", "software_name") || reader.attribute("/", "software_name") != "tidalfrag")
    throw ArtifactError(path.string() + " is an HDF5 file but not a tidalfrag artifact (no software_name "
                                        "'tidalfrag' on its root)");
  if (!reader.has_attribute("/", "schema_name"))
    throw ArtifactError(path.string() + ": the schema_name attribute is missing (the file is damaged; rerun the "
                                        "stage that writes it)");
  const std::string schema = reader.schema_name();
  const int version = reader.schema_version();
  // The stages' artifacts and the files they write beside them (the flyby's snapshots,
  // checkpoint and fragment tables), which `tidalfrag info` may be pointed at too: each
  // checked against its stage's schema (core/schema.hpp).
  const KnownSchema known = find_schema(schema);
  if (!known.contract) {
    std::string list;
    for (const auto& name : known_schema_names()) list += (list.empty() ? "" : ", ") + name;
    throw ArtifactError(path.string() + ": unknown schema '" + schema + "'; this build reads " + list);
  }
  const int expected_version = known.contract->schema ? known.contract->schema->version : 1;
  if (version != expected_version)
    throw ArtifactError(path.string() + ": schema '" + schema + "' version " + std::to_string(version) +
                        ", this build reads version " + std::to_string(expected_version) + " (rerun stage '" +
                        known.producer + "' to rewrite it)");
  // What the next stages read (docs/artifacts.md): absent means damaged or hand-made.
  if (known.contract->schema) {
    const std::string missing = first_missing_dataset(reader, *known.contract->schema);
    if (!missing.empty())
      throw ArtifactError(path.string() + ": dataset '" + missing + "' is missing (schema '" + schema +
                          "' has it; the file is damaged or was not written by stage '" + known.producer + "')");
  }
  check_artifact_content(path);  // finite, positive where physical
  // Every dataset must read (the file checksum passed; this catches what HDF5 rejects).
  // Bounded: HDF5 hard links can form a cycle, which `info`'s recursive walk must not meet.
  std::vector<std::pair<std::string, int>> groups = {{"/", 0}};
  std::size_t visited = 0;
  while (!groups.empty()) {
    const auto [group, depth] = groups.back();
    groups.pop_back();
    if (depth > 64 || ++visited > 100000)
      throw ArtifactError(path.string() + ": groups nest deeper than 64 levels or hold over 100000 objects "
                                          "(a link cycle? the file is damaged or not a tidalfrag artifact)");
    for (const auto& child : reader.list(group)) {
      const std::string name = group == "/" ? child : group + "/" + child;
      std::vector<std::size_t> shape;
      try {
        shape = reader.shape(name);
      } catch (const ArtifactError&) {
        groups.push_back({name, depth + 1});  // a group
        continue;
      }
      try {
        reader.read_doubles(name);
      } catch (const ArtifactError& numeric_error) {
        try {
          reader.read_strings(name);
        } catch (const ArtifactError&) {
          throw numeric_error;
        }
      }
    }
  }
}

namespace {

// --only and --from name stages of this scene, and not both.
void check_requested_stages(Plan& plan, const RunOptions& options) {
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
}

// The hash each selected stage's artifact should carry given what is on disk now, in
// dependency order: for the staleness check of an input whose producer does not run now
// (--only, --from). An artifact whose own inputs are stale is stale too.
std::map<std::string, std::string> expected_identities(const Plan& plan) {
  std::map<std::string, std::string> expected_identity;  // artifact -> identity if current, else a mark
  std::map<std::string, std::string> expected;           // artifact -> the hash it should carry
  for (const auto& s : plan.stages) {
    if (!s.selected) continue;
    std::map<std::string, std::string> inputs;
    for (const auto& in : s.inputs)
      inputs[in] = expected_identity.count(in) ? expected_identity[in] : input_identity(plan.artifact_path(in));
    const std::string artifact = s.stage->artifact();
    expected[artifact] = artifact_hash(s, inputs);
    const auto path = plan.artifact_path(artifact);
    expected_identity[artifact] =
        stored_hash(path) == expected[artifact] ? input_identity(path) : "stale:" + expected[artifact];
  }
  return expected;
}

// What one run of a plan has done so far.
struct RunState {
  std::map<std::string, std::string> expected;  // artifact -> the hash it should carry (expected_identities)
  std::set<std::string> rewritten;  // artifacts this run writes (or, dry, would write)
  std::set<std::string> current;    // artifacts this run wrote or found up to date
  bool started_from = true;         // --from: its stage has been reached
  int threads = 0;                  // chosen when the first stage runs: run_threads() samples the load
  bool scene_written = false;
  // Dry runs: artifacts another sweep point holds already, which a real run would link.
  std::map<std::string, std::filesystem::path> would_share;
};

// A stage's inputs: present and, when their producer is in this scene, up to date.
struct StageInputs {
  StageContext context;
  std::map<std::string, std::string> ids;  // artifact -> input_identity, for the cache key
  bool rewritten = false;                  // an input was (or, dry, would be) rewritten by this run
};

StageInputs stage_inputs(const Plan& plan, const PlannedStage& s, const RunOptions& options, const RunState& state,
                         bool in_scope) {
  const std::string name = s.stage->name();
  StageInputs r;
  r.context.scene = &plan.header;
  r.context.output_dir = plan.output_dir;
  r.context.resume_across_builds = options.resume_across_builds;
  for (const auto& in : s.inputs) {
    auto in_path = plan.artifact_path(in);
    // A dry run does not write what an earlier stage of this plan would: that input
    // is not missing, and the stage would run (its input would be new).
    if (options.dry_run && state.would_share.count(in)) {  // what a real run would link: those bytes
      r.ids[in] = input_identity(state.would_share.at(in));
      r.context.inputs[in] = in_path;
      continue;
    }
    if (options.dry_run && state.rewritten.count(in)) {
      r.rewritten = true;
      r.ids[in] = "would-be:" + state.expected.at(in);
      r.context.inputs[in] = in_path;
      continue;
    }
    if (in_scope && !std::filesystem::exists(in_path) && plan.external_inputs.count(in))
      throw UsageError("stage '" + name + "' needs " + in_path.string() + " (scene key inputs." + in +
                       "), which does not exist; build it first with a scene that runs stage '" +
                       producer_of(in) + "' into " + in_path.parent_path().string() + example_run_hint(in));
    if (in_scope && !std::filesystem::exists(in_path))
      throw UsageError("stage '" + name + "' needs " + in_path.string() + " (written by stage '" +
                       producer_of(in) + "'), which does not exist; run the scene without --only first" +
                       (plan.settings_folder ? std::string(" (with the same --set/--unset: their results go to "
                                                           "this folder of their own)")
                                             : std::string()));
    if (in_scope && state.expected.count(in) && !state.current.count(in) &&
        stored_hash(in_path) != state.expected.at(in))
      throw UsageError("stage '" + name + "' needs " + in_path.string() + ", which is stale (the scene or the code " +
                       "changed since it was written); rerun with --from " + producer_of(in));
    // Its physical content, before the stage trusts it (a NaN radius, a negative mass).
    if (in_scope && !options.dry_run) check_artifact_content(in_path);
    if (state.rewritten.count(in)) r.rewritten = true;
    r.ids[in] = input_identity(in_path);
    r.context.inputs[in] = in_path;
  }
  return r;
}

// Whether --only / --from put the stage in this run's scope, and whether they force it.
bool in_scope(const std::string& name, const RunOptions& options, RunState& state) {
  if (!options.only.empty()) return name == options.only;
  if (!options.from.empty()) {
    if (name == options.from) state.started_from = true;
    return state.started_from;
  }
  return true;
}

// "skipped" (out of scope), "reused" (its artifact carries this key), "would run" (dry),
// or empty: it runs.
std::string decide(const PlannedStage& s, const Plan& plan, const RunOptions& options, bool scope, bool forced,
                   const StageInputs& inputs, const std::string& key) {
  if (!scope) return "skipped";
  if (!forced && !inputs.rewritten && stored_hash(plan.artifact_path(s.stage->artifact())) == key) return "reused";
  if (options.dry_run) return "would run";
  return "";
}

// The artifact `file_name` of another sweep point that carries `key` (the same stage
// settings and the same input bytes), or empty; never this plan's own folder.
std::filesystem::path shared_artifact(const RunOptions& options, const Plan& plan, const std::string& file_name,
                                      const std::string& key) {
  std::error_code ec;
  for (const auto& folder : options.shared_folders) {
    if (std::filesystem::equivalent(folder, plan.output_dir, ec)) continue;
    const auto candidate = folder / file_name;
    if (stored_hash(candidate) == key) return candidate;
  }
  return {};
}

// Runs the stage into its artifact and commits it; the seconds it took.
double execute(PlannedStage& s, Plan& plan, StageInputs& inputs, const std::string& key, RunState& state) {
  const std::string name = s.stage->name();
  const auto path = plan.artifact_path(s.stage->artifact());
  if (state.threads == 0) state.threads = run_threads(plan.header.threads);
  inputs.context.threads = state.threads;
  inputs.context.follow_threads = load_follower(plan.header.threads);
  // Refuse before starting what cannot fit or would run for years.
  enforce_budgets(plan, name, s.stage->estimate(inputs.context), state.threads);
  log::info("stage " + name + ": running on " + std::to_string(state.threads) + " thread(s) -> " + path.string());
  set_interrupted_stage(name);
  Provenance provenance;
  provenance.schema_name = s.stage->schema_name();
  provenance.schema_version = s.stage->schema_version();
  provenance.resolved_scene_yaml = plan.resolved_scene_yaml;
  provenance.config_hash = s.config_hash;
  provenance.input_hashes = inputs.ids;
  provenance.artifact_hash = key;
  auto start = std::chrono::steady_clock::now();
  {
    ArtifactWriter writer(path, provenance);
    writer.set_attribute("/", "stage_config", s.config_yaml);
    log::Capture stage_lines;  // its warnings travel with its artifact (report, summary.json, info)
    s.stage->run(inputs.context, writer);
    writer.set_attribute("/", "warnings", join_lines(stage_lines.take_warnings()));
    writer.commit();
  }
  set_interrupted_stage("");
  if (!state.scene_written) {
    write_resolved_scene(plan);  // describes the artifact just committed
    state.scene_written = true;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

namespace {
// Each selected stage in order: skipped, reused, shared, would run (or share), or run.
std::vector<StageOutcome> run_stages(Plan& plan, const RunOptions& options, RunState& state) {
  std::vector<StageOutcome> outcomes;
  for (auto& s : plan.stages) {
    if (!s.selected) continue;
    const std::string name = s.stage->name();
    const std::string artifact = s.stage->artifact();
    StageOutcome outcome{name, plan.artifact_path(artifact).string(), "", 0.0, state.expected[artifact]};
    const bool scope = in_scope(name, options, state);
    const bool forced = options.force || (scope && (!options.only.empty() || !options.from.empty()));
    StageInputs inputs = stage_inputs(plan, s, options, state, scope);
    const std::string key = artifact_hash(s, inputs.ids);
    outcome.hash = key;
    outcome.status = decide(s, plan, options, scope, forced, inputs, key);
    if ((outcome.status.empty() || outcome.status == "would run") && !forced) {
      const auto source = shared_artifact(options, plan, plan.artifact_path(artifact).filename(), key);
      if (!source.empty()) {
        if (options.dry_run) {
          outcome.status = "would share";
          state.would_share[artifact] = source;
        } else {
          link_artifact(source, plan.artifact_path(artifact));
          outcome.status = "shared";
          log::info("stage " + name + ": another sweep point made it with the same settings and inputs; linked " +
                    source.string());
        }
      }
    }
    if (outcome.status == "reused" || outcome.status == "shared") {
      state.current.insert(artifact);
      if (outcome.status == "reused") log::info("stage " + name + ": up to date, reusing " + outcome.artifact_path);
    } else if (outcome.status == "would run") {
      state.rewritten.insert(artifact);
    } else if (outcome.status.empty()) {
      outcome.seconds = execute(s, plan, inputs, key, state);
      outcome.status = "ran";
      state.rewritten.insert(artifact);
      state.current.insert(artifact);
      log::info("stage " + name + ": done in " + format_duration(outcome.seconds));
    }
    outcomes.push_back(outcome);
  }
  return outcomes;
}
}  // namespace

std::map<std::string, std::string> artifact_states(const Plan& plan) {
  std::map<std::string, std::string> states;
  for (const auto& [artifact, hash] : expected_identities(plan)) {
    const auto path = plan.artifact_path(artifact);
    states[artifact] = !std::filesystem::exists(path) ? "missing" : stored_hash(path) == hash ? "current" : "stale";
  }
  return states;
}

std::vector<StageOutcome> run_plan(Plan& plan, const RunOptions& options) {
  check_requested_stages(plan, options);
  RunState state;
  state.expected = expected_identities(plan);
  state.started_from = options.from.empty();

  std::vector<StageOutcome> outcomes;
  check_path_length(plan.output_dir);  // too long for the temporaries below it: exit 2, nothing written
  create_output_directory(plan.output_dir);
  // Held until the last artifact is committed: two runs into one directory would
  // otherwise overwrite each other's scene copy and race on the cache.
  OutputLock lock(plan.output_dir);
  check_output_folder(plan, options.force);  // another scene's results: refused
  std::optional<TemporaryRecord> record;  // what this run's temporaries are, for the next run's cleanup
  std::optional<RunLog> run_log;           // <output_dir>/run.log: every line of every run, appended
  if (!options.dry_run) {
    record.emplace(plan.output_dir);
    run_log.emplace(plan.output_dir, plan.scene_file);
    report_removed_leftovers(*record, plan.output_dir);
  }

  // The error that stops the run (a budget refused, a stage failed) ends its run.log.
  try {
    outcomes = run_stages(plan, options, state);
  } catch (const std::exception& e) {
    if (run_log) run_log->record_error(e.what());
    throw;
  }
  // Every selected stage is now current with this scene: its copy says so.
  if (!options.dry_run && options.only.empty() && options.from.empty() && !state.scene_written)
    write_resolved_scene(plan);
  return outcomes;
}

void enforce_budgets(const Plan& plan, const std::string& name, const ResourceEstimate& need, int threads) {
  // A NaN compares false with every budget: an estimate that is not a finite number
  // (a derived step or stiffness overflowed) would pass both checks below unseen.
  if (!std::isfinite(need.memory_bytes) || need.memory_bytes < 0)
    throw UsageError("stage '" + name + "': its memory estimate is " + readable_number(need.memory_bytes, 3) + " (" +
                     need.detail + "), not a finite size; check " + need.key);
  if (!std::isfinite(need.cpu_seconds) || need.cpu_seconds < 0)
    throw UsageError("stage '" + name + "': its work estimate is " + readable_number(need.cpu_seconds, 3) +
                     " core-seconds (" + need.work_detail + "), not a finite time; check " + need.work_keys);
  const double budget = memory_budget(plan.header);
  if (need.memory_bytes > budget)
    throw UsageError("stage '" + name + "' would need about " + format_bytes(need.memory_bytes) + " of memory (" +
                     need.detail + "), above the budget of " + format_bytes(budget) +
                     (plan.header.memory_limit > 0 ? " (limits.memory_gib)" : " (80% of this machine's memory)") +
                     "; lower " + need.key + ", or raise limits.memory_gib if the machine has it");
  if (need.memory_bytes > 0)
    log::info("stage " + name + ": estimated peak memory " + format_bytes(need.memory_bytes) + " (" + need.detail + ")");
  // A run of years is a setting error, not a job: refuse it with the estimate.
  const double cpu_hours = need.cpu_seconds / constants::hour;
  if (cpu_hours > plan.header.cpu_hours_limit)
    throw UsageError("stage '" + name + "' would take about " + readable_number(cpu_hours, 3) + " core-hours (" +
                     need.work_detail + "; about " + readable_number(cpu_hours / std::max(1, threads), 3) + " h on " +
                     std::to_string(threads) + " thread(s)), above limits.max_cpu_hours = " +
                     readable_number(plan.header.cpu_hours_limit, 3) + "; change " + need.work_keys +
                     ", or raise limits.max_cpu_hours if the run is meant to be that long");
  if (need.cpu_seconds > 0)
    log::info("stage " + name + ": estimated " + readable_number(cpu_hours, 3) + " core-hours (" + need.work_detail + ")");
}

int check_stages_on_existing_inputs(const Plan& plan) {
  const int threads = run_threads(plan.header.threads);
  int checked = 0;
  for (const auto& s : plan.stages) {
    if (!s.selected) continue;
    StageContext context;
    context.scene = &plan.header;
    context.output_dir = plan.output_dir;
    context.threads = threads;
    bool all_there = true;
    for (const auto& in : s.inputs) {
      const auto path = plan.artifact_path(in);
      if (!plan.external_inputs.count(in) || !std::filesystem::exists(path)) all_there = false;
      context.inputs[in] = path;
    }
    if (!all_there || s.inputs.empty()) continue;
    for (const auto& [in, path] : context.inputs) check_artifact_content(path);
    enforce_budgets(plan, s.stage->name(), s.stage->estimate(context), threads);
    ++checked;
  }
  return checked;
}

}  // namespace tidalfrag::pipeline
