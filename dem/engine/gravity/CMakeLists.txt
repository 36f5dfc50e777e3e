# Self-gravity for the DEM: direct sum (reference) and Barnes-Hut octree.
add_library(tidalfrag_gravity
  source_checks.cpp
  direct_gravity.cpp
  octree.cpp
  interaction_list.cpp
  tree_gravity.cpp
  gravity_factory.cpp
  uniform_sphere_cloud.cpp
)
target_link_libraries(tidalfrag_gravity PUBLIC tidalfrag_core OpenMP::OpenMP_CXX)
# sqrt without errno lets the interaction-list loops vectorise (interaction_list.cpp).
target_compile_options(tidalfrag_gravity PRIVATE -fno-math-errno)
