# The aggregate stage: a rubble pile collapsed and settled by the engine, and its file.
add_library(tidalfrag_dem_aggregate
  aggregate_builder.cpp
  aggregate_io.cpp
  aggregate_stage.cpp
)
target_link_libraries(tidalfrag_dem_aggregate PUBLIC tidalfrag_dem_scene tidalfrag_dem_engine tidalfrag_dem_artifacts GSL::gsl)
