# The DEM engine. gravity/ is a sub-library (Barnes-Hut tree and direct sum).
add_subdirectory(gravity)
add_library(tidalfrag_dem_engine
  particles.cpp
  material.cpp
  neighbour_list.cpp
  block_displacement_check.cpp
  spatial_order.cpp
  contact_engine.cpp
  simulation.cpp
  checkpoint.cpp
  work_estimate.cpp
  build_info.cpp
)
target_link_libraries(tidalfrag_dem_engine PUBLIC tidalfrag_core tidalfrag_gravity OpenMP::OpenMP_CXX)
# The contact batches vectorise only when the compiler may evaluate both sides of a
# select and call sqrt without errno: neither option changes a result, only errno and
# FP flags.
set_source_files_properties(contact_engine.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
