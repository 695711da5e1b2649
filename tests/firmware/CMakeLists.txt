# Tests of the daemon rigd: configuration, state machine, and the whole daemon on the fakes.
rig_add_test(rigd_logic_test
  SOURCES config_test.cpp state_machine_test.cpp frame_sync_test.cpp bracket_merge_test.cpp
          calibration_session_test.cpp control_server_test.cpp
  LIBS rig_daemon)
target_compile_definitions(rigd_logic_test PRIVATE
  RIGD_CONF_EXAMPLE="${CMAKE_SOURCE_DIR}/firmware/rigd/rigd.conf.example")
add_library(rigd_test_fixture STATIC rigd_fixture.cpp)
target_link_libraries(rigd_test_fixture PUBLIC rig_daemon opencv_imgcodecs opencv_imgproc
  nlohmann_json::nlohmann_json rig_test_support)
target_compile_definitions(rigd_test_fixture PRIVATE RIG_BINARY_DIR="${CMAKE_BINARY_DIR}")
rig_add_test(rigd_daemon_test
  SOURCES daemon_test.cpp
  LIBS rigd_test_fixture rig_daemon rig_drivers_filesystem_fake)
add_dependencies(rigd_daemon_test rig)  # calibration mode runs `rig calibrate`
rig_add_test(rigd_cli_test
  SOURCES rigd_cli_test.cpp
  LIBS rigd_test_fixture)
add_dependencies(rigd_cli_test rigd rigctl)
rig_add_test(rigd_crash_test
  SOURCES rigd_crash_test.cpp
  LIBS rigd_test_fixture rig_storage
  LABELS crash)
add_dependencies(rigd_crash_test rigd)
rig_add_test(rigd_soak_test
  SOURCES rigd_soak_test.cpp
  LIBS rigd_test_fixture rig_storage
  LABELS soak)
add_dependencies(rigd_soak_test rigd)
