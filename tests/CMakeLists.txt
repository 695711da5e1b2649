# Unit and integration tests, run by ctest (label "unit" by default; slow ones have their own).
include(GoogleTest)

function(rig_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RIG_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    RIG_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(eval)
add_subdirectory(rnnet)
add_subdirectory(envlight)
add_subdirectory(depth)
add_subdirectory(synth)
add_subdirectory(rnnet_quality)
add_subdirectory(shading)
add_subdirectory(refine)
add_subdirectory(process)
add_subdirectory(calibration)
