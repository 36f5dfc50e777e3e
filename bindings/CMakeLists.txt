# tidalfrag._core, the pybind11 module behind python/tidalfrag/engine.py: the DEM
# engine and the thermal column in-process (bindings/Detect.cmake decides whether it is
# built). One translation unit, linked to the stage libraries the executable uses.
if(NOT TIDALFRAG_BUILD_PYTHON_MODULE OR NOT TARGET tidalfrag_pipeline)
  return()
endif()
# NO_EXTRAS: no link-time optimisation of the module (with it, the link reruns the
# optimiser serially over the whole stage libraries, minutes on a 2-core box).
pybind11_add_module(tidalfrag_python MODULE NO_EXTRAS tidalfrag_core.cpp)
set_target_properties(tidalfrag_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bindings/tidalfrag)
target_link_libraries(tidalfrag_python PRIVATE tidalfrag_pipeline)
install(TARGETS tidalfrag_python LIBRARY DESTINATION ${TIDALFRAG_PYTHON_INSTALL_DIR}/tidalfrag)
