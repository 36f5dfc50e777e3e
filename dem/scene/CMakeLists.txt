# The engine's scene sections (material, integration), read by both stages.
add_library(tidalfrag_dem_scene engine_sections.cpp)
target_link_libraries(tidalfrag_dem_scene PUBLIC tidalfrag_dem_engine tidalfrag_core)
