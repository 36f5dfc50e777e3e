# Light curves of tumbling fragments and the comparison with 'Oumuamua (docs/scene_lightcurve.md).
add_library(tidalfrag_lightcurve
  torque_free.cpp
  ellipsoid_mesh.cpp
  geometry.cpp
  periodogram.cpp
  comparison.cpp
  lightcurve_stage.cpp
  lightcurve_summary.cpp
)
target_link_libraries(tidalfrag_lightcurve PUBLIC tidalfrag_core GSL::gsl OpenMP::OpenMP_CXX)
