# The DEM, in three layers (docs/architecture.md "dem"), each its own library:
#   engine/     the soft-sphere engine: particles, material, contacts, gravity, the
#               integrator and its checkpoint; reads no scene
#   scene/      the engine's scene sections (material, integration), read by both stages
#   aggregate/  the aggregate stage: builds and stores a settled rubble pile
#   flyby/      the flyby stage: the stellar tide, the settled start, fragments, records
# An upper layer uses the ones below it, never the reverse. schema/ holds the artifacts'
# header-only schemas (what the other stages read); artifact_summaries.cpp summarises
# those artifacts for `tidalfrag info` and the report.
add_subdirectory(engine)
add_subdirectory(scene)
add_library(tidalfrag_dem_artifacts artifact_summaries.cpp)
target_link_libraries(tidalfrag_dem_artifacts PUBLIC tidalfrag_core)
add_subdirectory(aggregate)
add_subdirectory(flyby)
# Everything above: what the pipeline, the tests and the benchmarks link.
add_library(tidalfrag_dem INTERFACE)
target_link_libraries(tidalfrag_dem INTERFACE tidalfrag_dem_flyby tidalfrag_dem_aggregate tidalfrag_dem_scene tidalfrag_dem_engine)
