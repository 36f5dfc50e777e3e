# The Python package (python/tidalfrag) against artifacts the command line writes.
# Debian's /usr/bin/python3 with python3-h5py and python3-numpy, as the plot scripts use.
if(TARGET tidalfrag)
  add_test(NAME python.package
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/tests/test_package.py)
  set_tests_properties(python.package PROPERTIES LABELS physics TIMEOUT 300
    ENVIRONMENT "TIDALFRAG_BIN=$<TARGET_FILE:tidalfrag>;TIDALFRAG_SOURCE=${PROJECT_SOURCE_DIR}")
endif()

# tidalfrag.replaced / savefig, the writer every plot script uses (no binary needed).
add_test(NAME python.safe_write COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/tests/test_safe_write.py)
set_tests_properties(python.safe_write PROPERTIES LABELS unit TIMEOUT 60)

# tidalfrag.load verifies the C++ writer's whole-file checksum before h5py reads a byte
# (seeds: the sealed artifacts of fuzz/corpus/artifact; no binary needed).
add_test(NAME python.load_checksum COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/tests/test_load_checksum.py)
set_tests_properties(python.load_checksum PROPERTIES LABELS unit TIMEOUT 120
  ENVIRONMENT "TIDALFRAG_SOURCE=${PROJECT_SOURCE_DIR}")

# The Python fuzz target for tidalfrag.load (fuzz/fuzz_load.py): a 5 s smoke run, and
# the driver's own test that a crash or a hang is seen.
add_test(NAME python.fuzz_load COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/tests/test_fuzz_load.py)
set_tests_properties(python.fuzz_load PROPERTIES LABELS unit TIMEOUT 180
  ENVIRONMENT "TIDALFRAG_SOURCE=${PROJECT_SOURCE_DIR}")

# pip install of a copy of python/ into a target folder, cmake --install into a prefix,
# and __version__ against the project VERSION.
set(_tidalfrag_python_env "TIDALFRAG_SOURCE=${PROJECT_SOURCE_DIR};TIDALFRAG_BUILD_DIR=${CMAKE_BINARY_DIR};TIDALFRAG_PROJECT_VERSION=${PROJECT_VERSION}")
if(TARGET tidalfrag)
  list(APPEND _tidalfrag_python_env "TIDALFRAG_BIN=$<TARGET_FILE:tidalfrag>")
endif()
if(TIDALFRAG_BUILD_PYTHON_MODULE)
  list(APPEND _tidalfrag_python_env "TIDALFRAG_HAVE_CORE=1")
endif()
add_test(NAME python.install COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/tests/test_install.py)
set_tests_properties(python.install PROPERTIES LABELS physics TIMEOUT 300 ENVIRONMENT "${_tidalfrag_python_env}")

# The compiled bindings (bindings/, tidalfrag.engine) against the command line.
if(TIDALFRAG_BUILD_PYTHON_MODULE AND TARGET tidalfrag)
  add_test(NAME python.bindings COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/tests/test_bindings.py)
  set_tests_properties(python.bindings PROPERTIES LABELS physics TIMEOUT 300
    ENVIRONMENT "TIDALFRAG_SOURCE=${PROJECT_SOURCE_DIR};TIDALFRAG_BIN=$<TARGET_FILE:tidalfrag>;TIDALFRAG_CORE=${CMAKE_BINARY_DIR}/bindings")
endif()

# examples/figure3.py from a folder that is not the checkout (issue 33): it finds its
# scenes, package and executable relative to itself. (The installed copy is run the
# same way by python.install.)
if(TARGET tidalfrag)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/figure3_elsewhere)
  add_test(NAME python.figure3_elsewhere
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/figure3.py ${CMAKE_CURRENT_BINARY_DIR}/figure3_out
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/figure3_elsewhere)
  set_tests_properties(python.figure3_elsewhere PROPERTIES LABELS physics TIMEOUT 300
    ENVIRONMENT "TIDALFRAG_BIN=$<TARGET_FILE:tidalfrag>"
    PASS_REGULAR_EXPRESSION "wrote [^\n]*figure3_out/figure3.png")
endif()

# The tutorial (examples/tutorial.py) end to end, with shortened runs.
if(TARGET tidalfrag)
  add_test(NAME python.tutorial COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/tutorial.py)
  set(_tutorial_env "TIDALFRAG_BIN=$<TARGET_FILE:tidalfrag>;TIDALFRAG_TUTORIAL_QUICK=1;TIDALFRAG_TUTORIAL_OUT=${CMAKE_CURRENT_BINARY_DIR}/tutorial")
  if(TIDALFRAG_BUILD_PYTHON_MODULE)
    list(APPEND _tutorial_env "TIDALFRAG_CORE=${CMAKE_BINARY_DIR}/bindings")
  endif()
  set_tests_properties(python.tutorial PROPERTIES LABELS physics TIMEOUT 300 ENVIRONMENT "${_tutorial_env}")
endif()

# scripts/fig2a_piles_table.py redraws docs/figures/fig2a_n2000_piles.png from the
# committed table (no binary, no sweep needed).
add_test(NAME python.fig2a_piles_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fig2a_piles_table.py)
set_tests_properties(python.fig2a_piles_table PROPERTIES LABELS unit TIMEOUT 120
  ENVIRONMENT "TIDALFRAG_SOURCE=${PROJECT_SOURCE_DIR}")

# scripts/flyby_study.py --shapes (the Fig. 2 shape statistics of docs/flyby_results.md)
# on a hand-built table.
add_test(NAME python.flyby_study_shapes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flyby_study_shapes.py)
set_tests_properties(python.flyby_study_shapes PROPERTIES LABELS unit TIMEOUT 120
  ENVIRONMENT "TIDALFRAG_SOURCE=${PROJECT_SOURCE_DIR}")
