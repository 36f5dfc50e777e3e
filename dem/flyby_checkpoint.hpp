#pragma once
// The flyby's checkpoint: the engine's own (Simulation::write_checkpoint, schema
// tidalfrag.dem_checkpoint) in flyby_checkpoint/simulation.h5, and what the stage has
// recorded so far (RunRecord, dem/flyby_record.hpp; schema
// tidalfrag.flyby_checkpoint_state) in flyby_checkpoint/state.h5. Both are written at
// a gravity-interval boundary, where a restart continues bit for bit.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dem/flyby_record.hpp"
#include "dem/simulation.hpp"

namespace tidalfrag::dem {

struct CheckpointFiles {
  std::filesystem::path simulation, state;
};

// The two files under `output_dir`/flyby_checkpoint/.
CheckpointFiles checkpoint_files(const std::filesystem::path& output_dir);

// Writes both files (never into a symlinked folder); `key` identifies the run.
void write_checkpoint(const Simulation& sim, const RunRecord& rec, const std::string& key,
                      const CheckpointFiles& files);

// The saved record if the checkpoint belongs to this very run (same `key`: code,
// scene section, orbit, star and aggregate), with its step count in `steps`;
// otherwise nothing, and the reason is logged.
std::optional<RunRecord> read_checkpoint_state(const CheckpointFiles& files, const std::string& key,
                                               std::uint64_t* steps);

// Removes the two files and the folder if that leaves it empty; a symlinked folder is
// left alone (unlink never follows, rmdir does not remove links).
void remove_checkpoint_files(const CheckpointFiles& files);

}  // namespace tidalfrag::dem
