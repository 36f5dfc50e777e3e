tidalfrag_test(NAME test_core
  SOURCES test_units.cpp test_config.cpp test_kepler.cpp test_tidal.cpp test_rigid_body.cpp test_artifact.cpp
  LIBS tidalfrag_core
  LABELS unit)
