#pragma once
// The flyby's checkpoint: one file, flyby_checkpoint/simulation.h5 (schema
// tidalfrag.dem_checkpoint), holding the engine's state (Simulation::write_checkpoint)
// and, in its group `run/`, what the stage has recorded so far (RunRecord,
// dem/flyby_record.hpp) and the key of the run that wrote it. Written at a
// gravity-interval boundary, where a restart continues bit for bit; one file committed
// atomically, so the engine's state and the record can never come from different steps.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dem/flyby_record.hpp"
#include "dem/simulation.hpp"

namespace tidalfrag::dem {

// `output_dir`/flyby_checkpoint/simulation.h5.
std::filesystem::path checkpoint_file(const std::filesystem::path& output_dir);

// Writes it (never into a symlinked folder); `key` identifies the run;
// `segment_wall_time` is the wall time (s) of the segment that writes it, recorded with
// the earlier segments' (rec.earlier_wall_time) for the resumed run.
void write_checkpoint(const Simulation& sim, const RunRecord& rec, const std::string& key,
                      const std::filesystem::path& file, double segment_wall_time);

// The saved record if the checkpoint belongs to this very run (same `key`: code,
// scene section, orbit, star and aggregate), with its step count in `steps`;
// otherwise nothing, and the reason is logged.
std::optional<RunRecord> read_checkpoint_record(const std::filesystem::path& file, const std::string& key,
                                                std::uint64_t* steps);

// Removes the file, the state file an older version wrote beside it, and the folder if
// that leaves it empty; a symlinked folder is left alone (unlink never follows, rmdir
// does not remove links).
void remove_checkpoint_file(const std::filesystem::path& file);

}  // namespace tidalfrag::dem
