tidalfrag_test(NAME test_pipeline
  SOURCES test_cache.cpp test_sweep.cpp test_security.cpp test_summary.cpp test_descriptors.cpp
          test_artifact_reference.cpp
          test_thread_policy.cpp
  LIBS tidalfrag_pipeline
  LABELS unit)
if(TARGET tidalfrag)
  # The command line: exit codes and messages a user sees.
  add_test(NAME cli.help COMMAND tidalfrag --help)
  add_test(NAME cli.version COMMAND tidalfrag --version)
  # Exactly exit 2 (bad input), not any failure: a crash or exit 1 must fail this test.
  add_test(NAME cli.missing_scene_is_exit_2
    COMMAND bash -c "$<TARGET_FILE:tidalfrag> validate ${PROJECT_SOURCE_DIR}/configs/does_not_exist.yaml; rc=$?; echo \"exit $rc\"; [ $rc -eq 2 ]")
  # The README calls build/tidalfrag by that literal path, not through CMake.
  add_test(NAME cli.readme_binary_path_exists
    COMMAND bash -c "grep -q 'build/tidalfrag run configs/quickstart.yaml' ${PROJECT_SOURCE_DIR}/README.md && ${PROJECT_BINARY_DIR}/tidalfrag --version")
  set_tests_properties(cli.help cli.version cli.missing_scene_is_exit_2 cli.readme_binary_path_exists PROPERTIES LABELS unit)
endif()
if(TARGET tidalfrag)
  add_test(NAME pipeline.quickstart_end_to_end
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/quickstart_e2e.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
  set_tests_properties(pipeline.quickstart_end_to_end PROPERTIES LABELS physics TIMEOUT 600)
  add_test(NAME cli.bad_scene_is_exit_2_with_line
    COMMAND bash -c "out=$($<TARGET_FILE:tidalfrag> validate ${CMAKE_CURRENT_SOURCE_DIR}/bad_scene.yaml 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'bad_scene.yaml:6:3' && echo \"$out\" | grep -q \"did you mean 'eccentricity'\"")
  set_tests_properties(cli.bad_scene_is_exit_2_with_line PROPERTIES LABELS unit)
  add_test(NAME pipeline.fragments_of_a_flyby_state
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fragments_of_state.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
  set_tests_properties(pipeline.fragments_of_a_flyby_state PROPERTIES LABELS physics TIMEOUT 300)
  add_test(NAME cli.input_errors_exit_2_and_say_where
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/input_errors.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.input_errors_exit_2_and_say_where PROPERTIES LABELS unit TIMEOUT 120)
  add_test(NAME pipeline.ice_retreat_end_to_end
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ice_retreat_e2e.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
  set_tests_properties(pipeline.ice_retreat_end_to_end PROPERTIES TIMEOUT 120)
  add_test(NAME pipeline.dry_run_on_fresh_directory
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dry_run.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
  set_tests_properties(pipeline.dry_run_on_fresh_directory PROPERTIES LABELS unit TIMEOUT 120)
  # A shell test of the command line: SCRIPT TIDALFRAG SOURCE_DIR.
  function(tidalfrag_cli_test name script label timeout)
    add_test(NAME ${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout})
  endfunction()
  tidalfrag_cli_test(pipeline.results_kept_apart results_kept_apart.sh unit 120)
  tidalfrag_cli_test(pipeline.interrupted_flyby_kept interrupted_flyby_kept.sh physics 300)
  tidalfrag_cli_test(cli.edges cli_edges.sh unit 120)
  tidalfrag_cli_test(pipeline.threads_as_asked threads_as_asked.sh unit 120)
  tidalfrag_cli_test(pipeline.sweep_table sweep_table.sh unit 120)
  add_test(NAME pipeline.sweep_part_of_n
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_part.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
  set_tests_properties(pipeline.sweep_part_of_n PROPERTIES LABELS unit TIMEOUT 120)
  add_test(NAME cli.every_config_validates
    COMMAND bash -c "for f in ${PROJECT_SOURCE_DIR}/configs/*.yaml; do case $f in */sweep_*) continue;; esac; $<TARGET_FILE:tidalfrag> -q validate $f || exit 1; done")
  set_tests_properties(cli.every_config_validates PROPERTIES LABELS unit)
endif()
if(TIDALFRAG_USE_MPI AND TARGET tidalfrag)
  # Two ranks split a four-scene thermal sweep; every scene's artifact must appear.
  find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec)
  add_test(NAME pipeline.sweep_under_mpirun_2
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_mpi.sh ${MPIEXEC_PROGRAM} $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR})
  set_tests_properties(pipeline.sweep_under_mpirun_2 PROPERTIES LABELS unit TIMEOUT 300)
endif()
