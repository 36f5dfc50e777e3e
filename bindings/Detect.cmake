# Included by CMakeLists.txt before the stage libraries: decides whether bindings/
# builds the Python module tidalfrag._core, and if so compiles the libraries as
# position-independent code (-fPIC, the module links them into a shared object), with
# -fno-semantic-interposition so that the engine's calls inline as they do in the
# executable. PIC changes no result (the same instructions for the arithmetic).
# TIDALFRAG_PYTHON_BINDINGS: AUTO (when pybind11 and the Python headers are found;
# scripts/setup.sh installs Debian's pybind11-dev and python3-dev), ON, OFF.
set(TIDALFRAG_PYTHON_BINDINGS AUTO CACHE STRING "Build the Python module tidalfrag._core: AUTO, ON, OFF")
set_property(CACHE TIDALFRAG_PYTHON_BINDINGS PROPERTY STRINGS AUTO ON OFF)
set(TIDALFRAG_BUILD_PYTHON_MODULE OFF)
if(NOT TIDALFRAG_PYTHON_BINDINGS STREQUAL "OFF")
  # The interpreter the tests and plot scripts use (Debian's), not the first on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  if(TIDALFRAG_PYTHON_BINDINGS STREQUAL "ON")
    find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
    find_package(pybind11 CONFIG REQUIRED)
  else()
    find_package(Python QUIET COMPONENTS Interpreter Development.Module)
    if(Python_FOUND)
      find_package(pybind11 CONFIG QUIET)
    endif()
  endif()
  if(pybind11_FOUND)
    set(TIDALFRAG_BUILD_PYTHON_MODULE ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    include(CheckCXXCompilerFlag)
    check_cxx_compiler_flag(-fno-semantic-interposition TIDALFRAG_HAS_NO_SEMANTIC_INTERPOSITION)
    if(TIDALFRAG_HAS_NO_SEMANTIC_INTERPOSITION)
      add_compile_options(-fno-semantic-interposition)
    endif()
    message(STATUS "tidalfrag: Python bindings ON (pybind11 ${pybind11_VERSION}, ${Python_EXECUTABLE})")
  else()
    message(STATUS "tidalfrag: Python bindings OFF (pybind11 or the Python headers not found; "
                   "apt-get install pybind11-dev python3-dev)")
  endif()
endif()
