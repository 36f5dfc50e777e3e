# Benchmarks print their figures; they are not tests. Each module adds its own.
foreach(_module ${TIDALFRAG_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
