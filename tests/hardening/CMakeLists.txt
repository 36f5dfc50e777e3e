# Hardening: hostile scene files, damaged artifacts, full disks, concurrent runs.
tidalfrag_test(NAME test_artifact_faults
  SOURCES test_artifact_faults.cpp
  LIBS tidalfrag_pipeline
  LABELS unit
  TIMEOUT 60)

# The flyby's checkpoint folder and XDMF sidecar (tiny flybys of a few seconds each).
tidalfrag_test(NAME test_flyby_hygiene
  SOURCES test_flyby_hygiene.cpp
  LIBS tidalfrag_pipeline
  LABELS physics
  TIMEOUT 300)

if(TARGET tidalfrag)
  # tidalfrag validate on hostile input: exit 2, the file (and line) named, no crash or hang.
  foreach(_case malformed_yaml unclosed_quote tab_indent wrong_type_map wrong_type_list wrong_type_bool
                huge_number huge_integer huge_in_unit huge_power nan_string yaml_nan inf_string nan_integer
                deep_nesting deep_maps empty_file only_comments binary_junk nul_bytes scalar_document
                alias_bomb directory
                duplicate_key duplicate_section empty_value null_value empty_override underflow underflow_in_unit
                second_document snapshot_after_end snapshot_before_start unused_input fifo dev_zero oversized
                map_alias_cycle list_alias_cycle override_duplicate_key override_second_document override_cycle
                nul_in_value absurd_star_mass)
    add_test(NAME cli.bad_scene.${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_scene.sh $<TARGET_FILE:tidalfrag> ${_case})
    set_tests_properties(cli.bad_scene.${_case} PROPERTIES LABELS unit TIMEOUT 20)
  endforeach()
  # tidalfrag run into an unusable, full or busy output directory.
  foreach(_case unwritable_output_dir disk_full locked_output_dir concurrent_runs memory_budget work_budget validate_on_pile absurd_derived
                crafted_arrays crafted_thermal crafted_lightcurve disk_completely_full)
    add_test(NAME cli.run_faults.${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_run_faults.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR} ${_case})
    set_tests_properties(cli.run_faults.${_case} PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)
  endforeach()
  # Injection attempts through scene names, output directories and report paths.
  foreach(_case output_dir_quote name_quote name_semicolon name_subshell name_backticks name_quote_subshell
                name_traversal report_hostile_dir)
    add_test(NAME cli.injection.${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_injection.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR} ${_case})
    set_tests_properties(cli.injection.${_case} PROPERTIES LABELS unit TIMEOUT 60)
  endforeach()
  # Symlinks, hard links, stale temporaries and signals in an output directory.
  foreach(_case lock_symlink lock_hardlink lock_not_truncated planted_temporaries artifact_symlink report_symlinks
                stale_temporaries plot_symlinks sigterm_aggregate readonly_report sigterm_report sigint_report
                long_output_path sigint_validate_sweep sigterm_validate_sweep)
    add_test(NAME cli.symlinks.${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_symlinks.sh $<TARGET_FILE:tidalfrag> ${PROJECT_SOURCE_DIR} ${_case})
    set_tests_properties(cli.symlinks.${_case} PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)
  endforeach()
endif()

# The stability tests plug in here.
include(${CMAKE_CURRENT_SOURCE_DIR}/stability.cmake OPTIONAL)
