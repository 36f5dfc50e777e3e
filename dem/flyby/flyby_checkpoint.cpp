#include "dem/flyby/flyby_checkpoint.hpp"

#include <unistd.h>

#include <utility>

#include "core/artifact.hpp"
#include "core/hash.hpp"
#include "core/log.hpp"
#include "core/safe_file.hpp"
#include "dem/schema/dem_artifact.hpp"

namespace tidalfrag::dem {

namespace fs = std::filesystem;
namespace run_attr = dem_artifact::attr;

namespace {
// The group of the checkpoint file that holds the stage's record.
constexpr const char* kRunGroup = "run";
std::string in_run(const std::string& name) { return std::string(kRunGroup) + "/" + name; }

// The name a checkpoint of run key `run` is kept under, up to the build's part.
std::string aside_prefix(const std::string& run) { return "simulation." + content_hash(run).substr(0, 12) + "."; }
std::string aside_stem(const std::string& run, const std::string& build) {
  return aside_prefix(run) + content_hash(build).substr(0, 8);
}

// The run and build keys a checkpoint file carries; empty when they do not read.
std::pair<std::string, std::string> stored_keys(const fs::path& file) {
  try {
    ArtifactReader r(file);
    if (r.has(kRunGroup) && r.has_attribute(kRunGroup, run_attr::scene_key.name) &&
        r.has_attribute(kRunGroup, run_attr::build.name))
      return {r.attribute(kRunGroup, run_attr::scene_key.name), r.attribute(kRunGroup, run_attr::build.name)};
  } catch (const std::exception&) {
  }
  return {};
}

// `dir`/`stem`.h5, or `stem`-2.h5, -3, ... when that name is taken.
fs::path unused_name(const fs::path& dir, const std::string& stem) {
  for (int i = 1;; ++i) {
    const fs::path p = dir / (stem + (i == 1 ? std::string() : "-" + std::to_string(i)) + ".h5");
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(p, ec))) return p;
  }
}

bool is_regular_file_here(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(p, ec));
}
}  // namespace

fs::path checkpoint_file(const fs::path& output_dir) { return output_dir / "flyby_checkpoint" / "simulation.h5"; }

void remove_checkpoint_file(const fs::path& file) {
  const fs::path dir = file.parent_path();
  std::error_code ec;
  if (fs::is_symlink(dir, ec) || !fs::is_directory(fs::symlink_status(dir, ec))) return;
  ::unlink(file.c_str());
  ::unlink((dir / "state.h5").c_str());  // the record's own file before the two were merged
  ::rmdir(dir.c_str());  // fails, harmlessly, when anything else is in it
}

void keep_checkpoint_aside(const fs::path& file) {
  // In a linked folder nothing is renamed (the checkpoint writer refuses it too).
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(file.parent_path(), ec)) || !is_regular_file_here(file)) return;
  const auto [run, build] = stored_keys(file);
  const fs::path aside = unused_name(file.parent_path(), run.empty() ? "simulation.unreadable" : aside_stem(run, build));
  fs::rename(file, aside);  // the run holds the output folder's lock: the name stays free
  log::warn("flyby: kept the checkpoint this run does not continue as " + aside.string() +
            (run.empty() ? std::string(" (its keys do not read)")
                         : " (another flyby setting, star, orbit, aggregate or build; a run of those settings "
                           "resumes it)") +
            "; starting afresh");
}

bool restore_checkpoint(const fs::path& file, const CheckpointKey& key, bool across_builds) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(file, ec)) || !fs::is_directory(fs::symlink_status(file.parent_path(), ec)))
    return false;
  // This build's own first; then, when asked, the newest of another build.
  fs::path best;
  int best_rank = 0;
  fs::file_time_type best_time{};
  for (const auto& entry : fs::directory_iterator(file.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 3 || name.compare(name.size() - 3, 3, ".h5") != 0 || !is_regular_file_here(entry.path()))
      continue;
    for (const std::string* run : {&key.run, &key.legacy_run}) {
      if (run->empty() || name.rfind(aside_prefix(*run), 0) != 0) continue;
      const int rank = name.rfind(aside_stem(*run, key.build), 0) == 0 ? 2 : across_builds ? 1 : 0;
      const auto time = fs::last_write_time(entry.path(), ec);
      if (rank > best_rank || (rank == best_rank && rank > 0 && time > best_time)) {
        best = entry.path();
        best_rank = rank;
        best_time = time;
      }
    }
  }
  if (best.empty()) return false;
  fs::rename(best, file);
  log::info("flyby: brought back " + best.string() + ", the checkpoint of these settings kept earlier, as " +
            file.string());
  return true;
}

std::vector<std::string> builds_with(const RunRecord& rec, const std::string& build) {
  std::vector<std::string> out = rec.builds;
  if (out.empty() || out.back() != build) out.push_back(build);
  return out;
}

void write_checkpoint(const Simulation& sim, const RunRecord& rec, const CheckpointKey& key, const fs::path& file,
                      double segment_wall_time) {
  const fs::path dir = file.parent_path();
  create_directories_no_symlinks(dir.parent_path(), dir.filename());  // never into a linked folder
  sim.write_checkpoint(file, [&](ArtifactWriter& w) {
    write_attribute(w, run_attr::scene_key, key.run, kRunGroup);
    write_attribute(w, run_attr::build, key.build, kRunGroup);
    write(w, dem_artifact::checkpoint_builds, builds_with(rec, key.build));
    write_attribute(w, run_attr::next_exposure, rec.next_exposure, kRunGroup);
    write_attribute(w, run_attr::next_diagnostic, rec.next_diagnostic, kRunGroup);
    write_attribute(w, run_attr::checkpoint_wall_time, rec.earlier_wall_time + segment_wall_time, kRunGroup);
    write_attribute(w, run_attr::checkpoint_segments, rec.earlier_segments + 1, kRunGroup);
    write(w, dem_artifact::checkpoint_exposure, rec.exposure);
    write_series(w, in_run("series"), rec.series);
    write_start_record(w, rec, kRunGroup);
    write_convergence_state(w, rec, kRunGroup);
  });
}

std::optional<RunRecord> read_checkpoint_record(const fs::path& file, const CheckpointKey& key, bool across_builds,
                                                std::uint64_t* steps) {
  if (!fs::exists(file)) return std::nullopt;
  try {
    const ArtifactSchema& schema = dem_artifact::checkpoint_schema();
    ArtifactReader r(file, schema.name, schema.version);
    if (!r.has(kRunGroup) || !r.has_attribute(kRunGroup, run_attr::scene_key.name)) {
      log::warn("flyby: ignoring checkpoint " + file.string() + ": it was written by an older tidalfrag");
      return std::nullopt;
    }
    const std::string run = r.attribute(kRunGroup, run_attr::scene_key.name);
    if (run != key.run && (key.legacy_run.empty() || run != key.legacy_run)) {
      log::warn("flyby: ignoring checkpoint " + file.string() +
                ": it was written for a different flyby section, star, orbit or aggregate");
      return std::nullopt;
    }
    const std::string writer = r.attribute(kRunGroup, run_attr::build.name);
    if (writer != key.build) {
      if (!across_builds) {
        log::warn("flyby: ignoring checkpoint " + file.string() + ": it was written by build " + writer +
                  ", this is " + key.build + " (a run continues bit for bit only with its own build; run again " +
                  "with --resume-across-builds to continue it with this one)");
        return std::nullopt;
      }
      log::warn("flyby: continuing the checkpoint of build " + writer + " with build " + key.build +
                " (--resume-across-builds): the result is not bit for bit either build's; dem.h5 lists both");
    }
    RunRecord rec;
    rec.builds = r.read_strings(dem_artifact::checkpoint_builds.name);
    *steps = static_cast<std::uint64_t>(r.attribute_double("/", run_attr::steps.name));
    rec.next_exposure = r.attribute_double(kRunGroup, run_attr::next_exposure.name);
    rec.next_diagnostic = r.attribute_double(kRunGroup, run_attr::next_diagnostic.name);
    if (r.has_attribute(kRunGroup, run_attr::checkpoint_wall_time.name))
      rec.earlier_wall_time = r.attribute_double(kRunGroup, run_attr::checkpoint_wall_time.name);
    if (r.has_attribute(kRunGroup, run_attr::checkpoint_segments.name))
      rec.earlier_segments =
          static_cast<std::int64_t>(r.attribute_double(kRunGroup, run_attr::checkpoint_segments.name));
    rec.exposure = r.read_doubles(dem_artifact::checkpoint_exposure.name);
    rec.series = read_series(r, in_run("series"));
    read_start_record(r, rec, kRunGroup);
    const std::string convergence = in_run(dem_artifact::convergence_state.name);
    if (r.has(convergence)) rec.convergence = r.read_doubles(convergence);
    return rec;
  } catch (const std::exception& e) {
    log::warn("flyby: ignoring unreadable checkpoint " + file.string() + ": " + e.what());
    return std::nullopt;
  }
}

}  // namespace tidalfrag::dem
