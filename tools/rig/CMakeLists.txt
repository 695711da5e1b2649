# The `rig` command line: one binary, one cmd_<name>.cpp per subcommand.
add_executable(rig
  cmd_eval.cpp
  main.cpp
)
target_link_libraries(rig PRIVATE rig_cli rig_core)
install(TARGETS rig RUNTIME DESTINATION bin)
target_link_libraries(rig PRIVATE rig_eval)
target_sources(rig PRIVATE cmd_light.cpp cmd_insert.cpp light_inputs.cpp)
target_link_libraries(rig PRIVATE rig_envlight rig_insert)
target_sources(rig PRIVATE cmd_depth.cpp)
target_link_libraries(rig PRIVATE rig_depth)
target_sources(rig PRIVATE cmd_synth.cpp)
target_link_libraries(rig PRIVATE rig_synth)
target_sources(rig PRIVATE cmd_cameras.cpp cmd_capture.cpp cmd_record.cpp cmd_replay.cpp camera_session.cpp)
target_link_libraries(rig PRIVATE rig_drivers_fake rig_drivers_v4l2 rig_drivers_recording rig_drivers_usb rig_drivers_gear360 rig_drivers_hevc rig_drivers_live nlohmann_json::nlohmann_json)
target_sources(rig PRIVATE cmd_rnnet.cpp cmd_rnnet_quantize.cpp rnnet_inputs.cpp)
target_link_libraries(rig PRIVATE rig_rnnet nlohmann_json::nlohmann_json)
target_link_libraries(rig PRIVATE rig_rnnet_shipped)
target_sources(rig PRIVATE cmd_process.cpp)
target_link_libraries(rig PRIVATE rig_process)
target_compile_definitions(rig PRIVATE RIG_VERSION="${PROJECT_VERSION}")
target_sources(rig PRIVATE cmd_calibrate.cpp cmd_stitch.cpp)
target_link_libraries(rig PRIVATE rig_calibration)
