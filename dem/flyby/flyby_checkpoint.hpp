#pragma once
// The flyby's checkpoint: one file, flyby_checkpoint/simulation.h5 (schema
// tidalfrag.dem_checkpoint), holding the engine's state (Simulation::write_checkpoint)
// and, in its group `run/`, what the stage has recorded so far (RunRecord,
// dem/flyby/flyby_record.hpp) and the key of the run that wrote it. Written at a
// gravity-interval boundary, where a restart continues bit for bit; one file committed
// atomically, so the engine's state and the record can never come from different steps.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dem/flyby/flyby_record.hpp"
#include "dem/engine/simulation.hpp"

namespace tidalfrag::dem {

// `output_dir`/flyby_checkpoint/simulation.h5.
std::filesystem::path checkpoint_file(const std::filesystem::path& output_dir);

// What a checkpoint must match to be resumed: the run (a hash of the resolved flyby
// section, star, orbit and aggregate) and the build that wrote it (version+commit).
// Only the same build continues a run bit for bit; another build may continue it
// when asked (`tidalfrag run --resume-across-builds`).
struct CheckpointKey {
  std::string run;
  std::string build;
  std::string legacy_run = {};  // also accepted: the run key of earlier versions (empty: none)
};

// Writes it (never into a symlinked folder) under `key`; `segment_wall_time` is the
// wall time (s) of the segment that writes it, recorded with the earlier segments'
// (rec.earlier_wall_time) for the resumed run, and key.build joins rec.builds.
void write_checkpoint(const Simulation& sim, const RunRecord& rec, const CheckpointKey& key,
                      const std::filesystem::path& file, double segment_wall_time);

// The saved record if the checkpoint belongs to this run (key.run) and was written by
// this build (key.build), or by another build when `across_builds`; its step count in
// `steps`. Otherwise nothing, and the reason is logged (with the option to use when
// only the build differs).
std::optional<RunRecord> read_checkpoint_record(const std::filesystem::path& file, const CheckpointKey& key,
                                                bool across_builds, std::uint64_t* steps);

// A checkpoint this run will not continue (another run's or another build's, one the
// scene says not to resume, one that does not read) is never overwritten: it is renamed
// beside `file`, to simulation.<run>.<build>.h5 (12 and 8 hex digits of hashes of its
// keys; "unreadable" for a file whose keys do not read), never over another file, and
// the log says where. Nothing happens when `file` does not exist or its folder is a
// symbolic link.
void keep_checkpoint_aside(const std::filesystem::path& file);

// Brings back a checkpoint of this run that keep_checkpoint_aside() moved away earlier
// (the scene went back to these settings), when `file` does not exist: the one of this
// build, or with `across_builds` the newest of any build. True when one came back.
bool restore_checkpoint(const std::filesystem::path& file, const CheckpointKey& key, bool across_builds);

// rec.builds with `build` appended unless it is the last one already.
std::vector<std::string> builds_with(const RunRecord& rec, const std::string& build);

// Removes the file, the state file an older version wrote beside it, and the folder if
// that leaves it empty; a symlinked folder is left alone (unlink never follows, rmdir
// does not remove links).
void remove_checkpoint_file(const std::filesystem::path& file);

}  // namespace tidalfrag::dem
