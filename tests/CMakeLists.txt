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
  # Labels are set after discovery from the TEST_LIST variable: a list-valued LABELS
  # passed through gtest_discover_tests(PROPERTIES ...) keeps only its first entry.
  gtest_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES TIMEOUT ${T_TIMEOUT}
    TEST_LIST ${T_NAME}_TESTS
    DISCOVERY_TIMEOUT 60)
  set(_labels_file ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_labels.cmake)
  file(WRITE ${_labels_file}
       "if(${T_NAME}_TESTS)\n  set_tests_properties(\${${T_NAME}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_file})
endfunction()

add_subdirectory(core)
if(TARGET tidalfrag_pipeline)
  add_subdirectory(hardening)  # faults, hostile input, concurrent runs
endif()
foreach(_module ${TIDALFRAG_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
add_subdirectory(python)     # the Python package
add_subdirectory(docs)       # the manual's marked commands, run as written
add_subdirectory(stability)  # numerical stability suite across modules (label stability)
