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
)
add_dependencies(tidalfrag_core tidalfrag_code_version)
target_include_directories(tidalfrag_core PUBLIC
  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
# HDF5 is used only behind core/artifact.hpp; yaml-cpp behind core/config.hpp (its
# header still names YAML::Node, so the link stays public).
# GSL is linked by the modules that use it (dynamics), not by core.
target_link_libraries(tidalfrag_core PUBLIC Eigen3::Eigen HDF5::HDF5 yaml-cpp)
