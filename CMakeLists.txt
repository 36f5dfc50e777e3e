cmake_minimum_required(VERSION 3.18)
project(tidalfrag VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TIDALFRAG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TIDALFRAG_SANITIZE_THREAD "Build with ThreadSanitizer (clang + libomp; scripts/tsan_dem.sh)" OFF)
set(TIDALFRAG_MPI AUTO CACHE STRING "Build the MPI sweep driver: AUTO (when MPI is found), ON (required), OFF")
set_property(CACHE TIDALFRAG_MPI PROPERTY STRINGS AUTO ON OFF)
option(TIDALFRAG_BUILD_TESTS "Build the test suite" ON)
option(TIDALFRAG_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(TIDALFRAG_FUZZ "Build the libFuzzer targets in fuzz/ (clang; adds ASan+UBSan)" OFF)
option(TIDALFRAG_NATIVE "Compile for the host's vector instructions (-march=native); results are then not bitwise portable" OFF)

add_compile_options(-Wall -Wextra)
option(TIDALFRAG_WERROR "Treat compiler warnings as errors" OFF)
if(TIDALFRAG_WERROR)
  add_compile_options(-Werror)
endif()
if(TIDALFRAG_NATIVE)
  add_compile_options(-march=native)
  add_compile_definitions(TIDALFRAG_NATIVE_BUILD)
endif()
if(TIDALFRAG_SANITIZE AND TIDALFRAG_SANITIZE_THREAD)
  message(FATAL_ERROR "TIDALFRAG_SANITIZE and TIDALFRAG_SANITIZE_THREAD cannot be combined: "
                      "ThreadSanitizer and AddressSanitizer need separate builds")
endif()
if(TIDALFRAG_SANITIZE)
  # No recovery: the first UBSan report aborts the test, so CI cannot scroll past it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(TIDALFRAG_SANITIZE_THREAD)
  # gcc's libgomp is not instrumented (false races); build with clang, whose libomp
  # talks to TSan through the Archer tool (docs/limits.md, "ThreadSanitizer").
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(TIDALFRAG_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
include(bindings/Detect.cmake)  # the optional Python module (before the libraries: -fPIC)
include(cmake/FindSundialsCvode.cmake)
# TIDALFRAG_USE_MPI: the MPI sweep driver is built (AUTO: whenever MPI is installed,
# which scripts/setup.sh does, so CI runs the mpirun test).
set(TIDALFRAG_USE_MPI OFF)
if(TIDALFRAG_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(TIDALFRAG_USE_MPI ON)
elseif(TIDALFRAG_MPI STREQUAL "AUTO")
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(TIDALFRAG_USE_MPI ON)
  endif()
elseif(NOT TIDALFRAG_MPI STREQUAL "OFF")
  message(FATAL_ERROR "TIDALFRAG_MPI must be AUTO, ON or OFF (got '${TIDALFRAG_MPI}')")
endif()
message(STATUS "tidalfrag: MPI sweep driver ${TIDALFRAG_USE_MPI} (TIDALFRAG_MPI=${TIDALFRAG_MPI})")

# Version baked into artifacts for provenance; the commit (and a dirty marker) is taken
# at every build, not at configure time: target tidalfrag_code_version regenerates
# generated/core/code_version.cpp when it changes (cmake/CodeVersion.cmake).
set(TIDALFRAG_CODE_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/core/code_version.cpp)
add_custom_target(tidalfrag_code_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${TIDALFRAG_CODE_VERSION_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/CodeVersion.cmake
  BYPRODUCTS ${TIDALFRAG_CODE_VERSION_CPP}
  COMMENT "code version (git commit, dirty marker)"
  VERBATIM)
if(NOT EXISTS ${TIDALFRAG_CODE_VERSION_CPP})
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${TIDALFRAG_CODE_VERSION_CPP}
                  -P ${CMAKE_SOURCE_DIR}/cmake/CodeVersion.cmake)
endif()
configure_file(core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/core/version.hpp @ONLY)

# The installed executable keeps the run path of its libraries (HDF5 serial lives in
# a private directory on Debian), so `cmake --install` output runs as it is.
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)

# Modules to build; a subset (e.g. -DTIDALFRAG_MODULES=thermal) speeds up work on one
# stage. The pipeline and the tidalfrag executable need all of them.
set(TIDALFRAG_MODULES "dem;thermal;dynamics;lightcurve;pipeline" CACHE STRING "Stage modules to build")
add_subdirectory(core)
foreach(_module ${TIDALFRAG_MODULES})
  add_subdirectory(${_module})
endforeach()

if(TIDALFRAG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(TIDALFRAG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
# Python: the package's install (python/) and the optional pybind11 module (bindings/).
add_subdirectory(python)
add_subdirectory(bindings)

# cmake --install build --prefix PREFIX: the executable in PREFIX/bin; the Python
# package, plot scripts and scenes in PREFIX/share/tidalfrag; the docs in
# PREFIX/share/doc/tidalfrag. The executable finds its plot scripts relative to
# itself (../share/tidalfrag/scripts), the package finds the executable (../../../bin).
include(GNUInstallDirs)
if(TARGET tidalfrag)
  install(TARGETS tidalfrag RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY python/tidalfrag DESTINATION ${CMAKE_INSTALL_DATADIR}/tidalfrag/python
        PATTERN "__pycache__" EXCLUDE)
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/examples/figure3.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tidalfrag/examples)
file(GLOB _tidalfrag_plot_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*.py)
install(PROGRAMS ${_tidalfrag_plot_scripts} DESTINATION ${CMAKE_INSTALL_DATADIR}/tidalfrag/scripts)
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tidalfrag/configs)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE CITATION.cff CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
