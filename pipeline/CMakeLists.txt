add_library(tidalfrag_pipeline
  registry.cpp
)
target_link_libraries(tidalfrag_pipeline PUBLIC tidalfrag_core)
add_executable(tidalfrag main.cpp)
target_link_libraries(tidalfrag PRIVATE tidalfrag_pipeline)
