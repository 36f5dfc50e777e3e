tidalfrag_test(NAME test_pipeline
  SOURCES test_cache.cpp test_sweep.cpp
  LIBS tidalfrag_pipeline
  LABELS unit)
if(TARGET tidalfrag)
  # The command line: exit codes and messages a user sees.
  add_test(NAME cli.help COMMAND tidalfrag --help)
  add_test(NAME cli.version COMMAND tidalfrag --version)
  add_test(NAME cli.missing_scene_is_exit_2 COMMAND tidalfrag validate ${PROJECT_SOURCE_DIR}/configs/does_not_exist.yaml)
  set_tests_properties(cli.missing_scene_is_exit_2 PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(cli.help cli.version cli.missing_scene_is_exit_2 PROPERTIES LABELS unit)
endif()
