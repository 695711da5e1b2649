# Unit and integration tests, run by ctest (label "unit" by default; slow ones have their own).
include(GoogleTest)

# A cross-built test runs under the emulator (qemu user mode), 10-50x slower than natively
# (OpenCV's corner search the most), so its timeout is the native one scaled, rather than the
# slow tests being left out of the emulated suite. A TIMEOUT property wins over ctest --timeout.
if(CMAKE_CROSSCOMPILING)
  set(RIG_NATIVE_TEST_TIMEOUT 600 CACHE STRING "native per-test timeout, s (run-tests.sh --timeout)")
  set(RIG_EMULATION_TIMEOUT_SCALE 5 CACHE STRING "emulated tests may take this many times longer")
  math(EXPR rig_emulated_test_timeout "${RIG_NATIVE_TEST_TIMEOUT} * ${RIG_EMULATION_TIMEOUT_SCALE}")
  set(rig_test_timeout TIMEOUT ${rig_emulated_test_timeout})
endif()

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
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" ${rig_test_timeout}
    DISCOVERY_TIMEOUT 60)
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
add_subdirectory(normals)
add_subdirectory(shading)
add_subdirectory(refine)
add_subdirectory(process)
add_subdirectory(calibration)
add_subdirectory(firmware)
add_subdirectory(storage)
add_subdirectory(packaging)
