add_executable(bench_dem bench_dem.cpp dense_pile.cpp)
target_link_libraries(bench_dem PRIVATE tidalfrag_dem)
# Material calibration by spin-up to failure (docs/scene_flyby.md)
add_executable(spin_failure spin_failure.cpp)
target_link_libraries(spin_failure PRIVATE tidalfrag_dem)

foreach(_sub gravity)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_sub}/CMakeLists.txt)
    add_subdirectory(${_sub})
  endif()
endforeach()
# The engine on a real (dispersed) flyby state, from a flyby checkpoint
add_executable(bench_flyby_state bench_flyby_state.cpp)
target_link_libraries(bench_flyby_state PRIVATE tidalfrag_dem)
