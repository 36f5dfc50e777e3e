# Locate SUNDIALS CVODE and the serial vector / band matrix / band solver pieces it
# needs. Debian's SUNDIALSConfig.cmake pulls in every optional backend (Trilinos,
# SuperLU, ...), so we find the few libraries we use directly.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
set(_sundials_targets "")
foreach(_lib cvode nvecserial sunmatrixband sunlinsolband)
  find_library(SUNDIALS_${_lib}_LIBRARY NAMES sundials_${_lib})
  if(SUNDIALS_${_lib}_LIBRARY)
    list(APPEND _sundials_targets ${SUNDIALS_${_lib}_LIBRARY})
  elseif(_lib STREQUAL "cvode")
    message(FATAL_ERROR "SUNDIALS CVODE not found: install libsundials-dev")
  endif()
endforeach()
add_library(tidalfrag_sundials INTERFACE)
target_include_directories(tidalfrag_sundials INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(tidalfrag_sundials INTERFACE ${_sundials_targets})
message(STATUS "SUNDIALS CVODE: ${_sundials_targets}")
