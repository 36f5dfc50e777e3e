add_library(tidalfrag_core
  units.cpp
  config.cpp
  scene.cpp
  artifact.cpp
  kepler.cpp
  tidal.cpp
  rigid_body.cpp
  log.cpp
  json.cpp
  hash.cpp
  safe_file.cpp
  subprocess.cpp
  interrupt.cpp
  ${TIDALFRAG_CODE_VERSION_CPP}
  fragment_rule.cpp
  schema.cpp
  scene_tree.cpp
)
add_dependencies(tidalfrag_core tidalfrag_code_version)
target_include_directories(tidalfrag_core PUBLIC
  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
# HDF5 is used only behind core/artifact.hpp; yaml-cpp only inside core
# (core/config.cpp, core/scene_tree.cpp, through core/yaml_path.hpp), so its link is
# private: nothing above core sees a YAML type.
# GSL is linked by the modules that use it (dynamics), not by core.
target_link_libraries(tidalfrag_core PUBLIC Eigen3::Eigen HDF5::HDF5)
target_link_libraries(tidalfrag_core PRIVATE yaml-cpp)
