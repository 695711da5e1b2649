# rig_test_support: helpers shared by test suites (starting programs of this build, `rig`).
add_library(rig_test_support program_launcher.cpp rig_cli.cpp)
target_compile_definitions(rig_test_support PRIVATE RIG_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(rig_test_support PUBLIC GTest::gtest)
# A cross-built test runs under the emulator, and so must every program it starts.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  foreach(word IN LISTS CMAKE_CROSSCOMPILING_EMULATOR)
    if(word MATCHES " ")
      message(FATAL_ERROR "CMAKE_CROSSCOMPILING_EMULATOR word '${word}' contains a space; "
                          "tests/support/program_launcher.cpp splits the emulator on spaces")
    endif()
  endforeach()
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " rig_test_emulator)
  target_compile_definitions(rig_test_support PRIVATE RIG_TEST_EMULATOR="${rig_test_emulator}")
endif()
# A rendered rig synth room and its capture, for the pipeline suites.
add_library(rig_test_rooms rendered_room.cpp)
target_link_libraries(rig_test_rooms PUBLIC rig_process rig_synth rig_core)
rig_add_test(program_launcher_test SOURCES program_launcher_test.cpp LIBS rig_test_support)
