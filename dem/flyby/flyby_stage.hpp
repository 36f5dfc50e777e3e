#pragma once
// The tidal flyby stage (docs/model.md section 6; paper Figs. 1-2): takes the
// settled rubble pile of aggregate.h5 past the star on the scene's orbit, optionally
// switches cohesion on after periastron (sintering), and writes dem.h5: the final
// particle state and one row per fragment (docs/artifacts.md). Scene keys are
// documented in docs/scene_flyby.md.
#include <cstddef>
#include <filesystem>
#include <memory>

#include "core/stage.hpp"

namespace tidalfrag::dem {

// Stage "flyby": artifact "dem", input "aggregate", scene section "flyby".
std::unique_ptr<tidalfrag::Stage> make_flyby_stage();

struct FlybyConfig;

// `tidalfrag fragments SCENE STATE` (the stage's command, core/stage.hpp StageCommand):
// the fragment table of a particle state the flyby wrote (a snapshot, its checkpoint
// or dem.h5) under the scene's flyby configuration: what dem.h5 would hold had the run
// ended at that state's time, without exposure times (docs/artifacts.md, schema
// tidalfrag.dem_fragments). Returns the number of rows.
std::size_t write_fragments_of_state(const FlybyConfig& config, const std::filesystem::path& state,
                                     const std::filesystem::path& out);

}  // namespace tidalfrag::dem

namespace tidalfrag {
using dem::make_flyby_stage;
}  // namespace tidalfrag
