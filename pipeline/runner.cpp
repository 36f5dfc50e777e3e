#include "pipeline/runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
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

// scene.resolved.yaml, replaced atomically like the artifacts: a full disk leaves the
// previous copy in place.
void write_resolved_scene(const Plan& plan) {
  const auto final_path = plan.output_dir / "scene.resolved.yaml";
  auto temp_path = final_path;
  temp_path += ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(temp_path);
    out << "# resolved from " << plan.scene_file << " (SI units, defaults filled in)\n"
        << plan.resolved_scene_yaml << "\n";
    out.flush();
    if (!out) {
      const int err = errno;
      out.close();
      std::error_code ec;
      std::filesystem::remove(temp_path, ec);
      throw ArtifactWriteError("cannot write " + temp_path.string() + ": " +
                               (err ? std::strerror(err) : "write failed") + " (disk full or out of quota?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp_path, final_path, ec);
  if (ec) {
    std::filesystem::remove(temp_path, ec);
    throw ArtifactWriteError("cannot rename " + temp_path.string() + " to " + final_path.string());
  }
}

}  // namespace

std::filesystem::path OutputLock::lock_path(const std::filesystem::path& output_dir) {
  return output_dir / ".tidalfrag.lock";
}

OutputLock::OutputLock(const std::filesystem::path& output_dir) {
  const auto path = lock_path(output_dir);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw UsageError("cannot open the lock file " + path.string() + ": " + std::strerror(errno) +
                     "; is the output directory writable?");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    char buf[32] = {};
    ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    if (n > 0) holder = std::string(buf, static_cast<std::size_t>(n));
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw UsageError("output directory " + output_dir.string() + " is in use by another tidalfrag run" +
                       (holder.empty() ? std::string() : " (pid " + holder + ")") + ", which holds " + path.string() +
                       "; wait for it to finish or write elsewhere with --out");
    throw UsageError("cannot lock " + path.string() + ": " + std::strerror(err));
  }
  // Who holds it, for the message above; the lock itself is the flock, not this text.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
    (void)written;
  }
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
  const int version = reader.has_attribute("/", "schema_version")
                          ? static_cast<int>(reader.attribute_double("/", "schema_version"))
                          : -1;
  // The stages' artifacts, and the flyby's own checkpoint files (dem/checkpoint.cpp,
  // dem/flyby_stage.cpp), which `tidalfrag info` may be pointed at too.
  std::map<std::string, std::pair<int, std::string>> known = {
      {"tidalfrag.dem_checkpoint", {1, "flyby"}}, {"tidalfrag.flyby_checkpoint_state", {1, "flyby"}}};
  for (const auto& stage : make_available_stages())
    known[stage->schema_name()] = {stage->schema_version(), stage->name()};
  auto it = known.find(schema);
  if (it == known.end()) {
    std::string list;
    for (const auto& [name, entry] : known) list += (list.empty() ? "" : ", ") + name;
    throw ArtifactError(path.string() + ": unknown schema '" + schema + "'; this build reads " + list);
  }
  if (version != it->second.first)
    throw ArtifactError(path.string() + ": schema '" + schema + "' version " + std::to_string(version) +
                        ", this build reads version " + std::to_string(it->second.first) +
                        " (rerun stage '" + it->second.second + "' to rewrite it)");
  // What the next stages read (docs/artifacts.md): absent means damaged or hand-made.
  static const std::map<std::string, std::vector<std::string>> required = {
      {"tidalfrag.aggregate", {"particles/position", "particles/velocity", "particles/spin", "particles/radius",
                               "particles/mass"}},
      {"tidalfrag.dem", {"fragments/mass", "fragments/a", "fragments/b", "fragments/c", "fragments/bulk_density",
                         "fragments/escaping", "fragments/v_infinity", "fragments/effective_spin_period",
                         "fragments/periastron_distance", "fragments/eccentricity", "fragments/exposure_time"}},
      {"tidalfrag.drift", {"time", "bodies/speed"}},
      {"tidalfrag.outgassing", {"bodies/verdict"}},
  };
  auto needed = required.find(schema);
  if (needed != required.end())
    for (const auto& name : needed->second)
      if (!reader.has(name))
        throw ArtifactError(path.string() + ": dataset '" + name + "' is missing (schema '" + schema +
                            "' has it; the file is damaged or was not written by stage '" + it->second.second +
                            "')");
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
  create_output_directory(plan.output_dir);
  // Held until the last artifact is committed: two runs into one directory would
  // otherwise overwrite each other's scene copy and race on the cache.
  OutputLock lock(plan.output_dir);
  write_resolved_scene(plan);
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
      if (in_scope && !std::filesystem::exists(in_path) && plan.external_inputs.count(in))
        throw UsageError("stage '" + name + "' needs " + in_path.string() + " (scene key inputs." + in +
                         "), which does not exist; build it first with a scene that runs stage '" +
                         producer_of(in) + "' into " + in_path.parent_path().string() +
                         (in == "aggregate" ? " (e.g. tidalfrag run configs/aggregate_paper.yaml)" : ""));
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
