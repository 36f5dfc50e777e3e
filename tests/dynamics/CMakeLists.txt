tidalfrag_test(NAME test_dynamics_closed_forms
  SOURCES test_closed_forms.cpp test_ellipsoid_area.cpp test_outgassing_physics.cpp
  LIBS tidalfrag_dynamics
  LABELS physics)
tidalfrag_test(NAME test_dynamics_drift
  SOURCES test_drift_integrator.cpp test_ism_history.cpp
  LIBS tidalfrag_dynamics
  LABELS physics)
tidalfrag_test(NAME test_dynamics_stages
  SOURCES test_drift_stage.cpp test_outgassing_stage.cpp test_scene_files.cpp
  LIBS tidalfrag_dynamics
  LABELS unit)
