# The flyby stage: the stellar tide, the settled start, fragments, the run record,
# checkpoints and snapshots.
add_library(tidalfrag_dem_flyby
  tidal_field.cpp
  fragments.cpp
  flyby_config.cpp
  flyby_stage.cpp
  initial_spin.cpp
  relax.cpp
  flyby_convergence.cpp
  flyby_record.cpp
  flyby_checkpoint.cpp
  flyby_snapshots.cpp
)
target_link_libraries(tidalfrag_dem_flyby PUBLIC tidalfrag_dem_aggregate tidalfrag_dem_scene tidalfrag_dem_engine tidalfrag_dem_artifacts)
# The tide's per-particle loop vectorises only when sqrt may skip errno and both sides
# of a select may be evaluated: neither option changes a result.
set_source_files_properties(tidal_field.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
