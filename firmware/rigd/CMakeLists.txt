# rigd: the capture daemon (library rig_daemon with the logic, executables rigd and rigctl).
add_library(rig_daemon STATIC
  calibration_session.cpp
  camera_stream.cpp
  config.cpp
  control_server.cpp
  daemon.cpp
  daemon_log.cpp
  frame_sync.cpp
  job_runner.cpp
  loop_queue.cpp
  pair_capture.cpp
  replay_rig.cpp
  state_machine.cpp
  systemd_notify.cpp
)
target_link_libraries(rig_daemon PUBLIC rig_core rig_drivers rig_drivers_fake rig_storage
  rig_process rig_calibration nlohmann_json::nlohmann_json opencv_photo Threads::Threads
  PRIVATE PkgConfig::LIBSYSTEMD)
target_link_libraries(rig_daemon PRIVATE rig_rnnet_shipped)

# The real hardware, kept apart so the tests link only the fakes.
add_library(rig_daemon_live STATIC live_rig.cpp)
target_link_libraries(rig_daemon_live PUBLIC rig_daemon rig_drivers_live
  rig_drivers_gpio)

add_executable(rigd rigd_main.cpp)
target_link_libraries(rigd PRIVATE rig_daemon_live rig_cli)
add_executable(rigctl rigctl_main.cpp)
target_link_libraries(rigctl PRIVATE rig_daemon)
install(TARGETS rigd rigctl RUNTIME DESTINATION bin)
