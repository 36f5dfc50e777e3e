# tidalfrag_test(NAME <exe> SOURCES ... LIBS ... LABELS ...)
# One GoogleTest executable; each TEST becomes a CTest test carrying LABELS
# (unit, physics, figure3, slow). CI runs `ctest -LE slow`.
function(tidalfrag_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    TIDALFRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TIDALFRAG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Several labels must reach the generated test file as one list argument.
  string(REPLACE ";" "\\;" _labels "${T_LABELS}")
  gtest_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS "${_labels}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
foreach(_module ${TIDALFRAG_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
