tidalfrag_test(NAME test_dem_contact_model
  SOURCES test_contact_model.cpp
  LIBS tidalfrag_dem
  LABELS unit physics)

tidalfrag_test(NAME test_dem_contact_pieces
  SOURCES test_contact_pieces.cpp
  LIBS tidalfrag_dem
  LABELS unit)

tidalfrag_test(NAME test_dem_hertz
  SOURCES test_hertz_normal.cpp
  LIBS tidalfrag_dem
  LABELS unit physics)

tidalfrag_test(NAME test_dem_engine
  SOURCES test_engine.cpp
  LIBS tidalfrag_dem
  LABELS unit)

tidalfrag_test(NAME test_dem_conservation
  SOURCES test_conservation.cpp
  LIBS tidalfrag_dem
  LABELS physics)
tidalfrag_test(NAME test_dem_conservation_slow
  SOURCES test_conservation_slow.cpp
  LIBS tidalfrag_dem
  LABELS slow physics)

tidalfrag_test(NAME test_dem_aggregate
  SOURCES test_aggregate.cpp
  LIBS tidalfrag_dem
  LABELS unit physics)
tidalfrag_test(NAME test_dem_aggregate_slow
  SOURCES test_aggregate_slow.cpp
  LIBS tidalfrag_dem
  LABELS slow physics
  TIMEOUT 3600)

# Sub-folders owned by the gravity and flyby work are added when present.
foreach(_sub gravity flyby)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_sub}/CMakeLists.txt)
    add_subdirectory(${_sub})
  endif()
endforeach()

tidalfrag_test(NAME test_dem_work_estimate
  SOURCES test_work_estimate.cpp
  LIBS tidalfrag_dem
  LABELS unit)
