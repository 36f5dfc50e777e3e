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
