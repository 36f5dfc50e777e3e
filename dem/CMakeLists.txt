# DEM engine. gravity/ is a sub-library (Barnes-Hut tree and direct sum); the flyby
# pieces (tidal field, fragments, flyby stage) list their sources in flyby_sources.cmake.
add_subdirectory(gravity)
set(TIDALFRAG_FLYBY_SOURCES "")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/flyby_sources.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/flyby_sources.cmake)
endif()
add_library(tidalfrag_dem
  particles.cpp
  material.cpp
  neighbour_list.cpp
  block_displacement_check.cpp
  spatial_order.cpp
  contact_engine.cpp
  simulation.cpp
  checkpoint.cpp
  aggregate_builder.cpp
  aggregate_stage.cpp
  aggregate_io.cpp
  relax.cpp
  work_estimate.cpp
  build_info.cpp
  artifact_summaries.cpp
  ${TIDALFRAG_FLYBY_SOURCES}
)
target_link_libraries(tidalfrag_dem PUBLIC tidalfrag_core tidalfrag_gravity GSL::gsl OpenMP::OpenMP_CXX)
# The contact batches and the tide's per-particle loop vectorise only when the compiler
# may evaluate both sides of a select and call sqrt without errno: neither option
# changes a result, only errno and FP flags.
set_source_files_properties(contact_engine.cpp tidal_field.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
