# Flyby tests. Fast ones run by default; the paper's physics checks are
# labelled slow (docs/scene_flyby.md has the commands and the measured numbers).
tidalfrag_test(NAME test_flyby_tidal_field
  SOURCES test_tidal_field.cpp
  LIBS tidalfrag_dem
  LABELS unit physics)
tidalfrag_test(NAME test_flyby_fragments
  SOURCES test_fragments.cpp
  LIBS tidalfrag_dem
  LABELS unit physics)
tidalfrag_test(NAME test_flyby_stage
  SOURCES test_flyby_stage.cpp
  LIBS tidalfrag_dem
  LABELS physics
  TIMEOUT 300)
tidalfrag_test(NAME test_flyby_initial_spin
  SOURCES test_initial_spin.cpp
  LIBS tidalfrag_dem
  LABELS physics
  TIMEOUT 300)
tidalfrag_test(NAME test_flyby_restart_exact
  SOURCES test_flyby_restart_exact.cpp
  LIBS tidalfrag_dem
  LABELS physics)
tidalfrag_test(NAME test_flyby_physics
  SOURCES test_flyby_physics.cpp
  LIBS tidalfrag_dem
  LABELS slow physics
  TIMEOUT 3600)
tidalfrag_test(NAME test_flyby_start
  SOURCES test_flyby_start.cpp
  LIBS tidalfrag_dem
  LABELS physics
  TIMEOUT 300)
tidalfrag_test(NAME test_flyby_checkpoint_key
  SOURCES test_flyby_checkpoint_key.cpp
  LIBS tidalfrag_dem
  LABELS unit)
