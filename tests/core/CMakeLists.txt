tidalfrag_test(NAME test_core
  SOURCES test_units.cpp test_config.cpp test_effect_set.cpp test_kepler.cpp test_tidal.cpp test_rigid_body.cpp
          test_artifact.cpp
  LIBS tidalfrag_core
  LABELS unit)

# SIGINT/SIGTERM cleanup (core/interrupt.hpp): temporaries near PATH_MAX, scratch folders,
# child process groups; death tests.
tidalfrag_test(NAME test_interrupt
  SOURCES test_interrupt.cpp
  LIBS tidalfrag_core
  LABELS unit
  TIMEOUT 60)
