# `cmake --install`: the package where the interpreter looks, PREFIX/lib/python3.X/
# dist-packages (Debian; site-packages elsewhere), with the compiled module
# tidalfrag._core when bindings/ builds it. With the default prefix /usr/local that is
# on Debian's sys.path; for another prefix put it on PYTHONPATH. (The plot scripts keep
# their own copy in PREFIX/share/tidalfrag/python, CMakeLists.txt.)
if(NOT DEFINED TIDALFRAG_PYTHON_INSTALL_DIR)
  set(_python /usr/bin/python3)
  if(NOT EXISTS ${_python})
    find_program(_python NAMES python3)
  endif()
  execute_process(COMMAND ${_python} -c
    "import sys; d = 'dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages'; print('lib/python%d.%d/%s' % (sys.version_info[0], sys.version_info[1], d))"
    OUTPUT_VARIABLE _dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR _dir STREQUAL "")
    set(_dir lib/python3/dist-packages)
  endif()
  set(TIDALFRAG_PYTHON_INSTALL_DIR ${_dir} CACHE STRING "Where cmake --install puts the Python package (relative to the prefix)")
endif()
install(DIRECTORY tidalfrag DESTINATION ${TIDALFRAG_PYTHON_INSTALL_DIR} PATTERN "__pycache__" EXCLUDE)
