# Tests of the drivers against their system-boundary fakes.
rig_add_test(drivers_gpio_test
  SOURCES gpio_test.cpp
  LIBS rig_drivers_fake rig_drivers_gpio)
rig_add_test(drivers_recording_test
  SOURCES recording_test.cpp
  LIBS rig_drivers_fake rig_drivers_recording)
rig_add_test(drivers_v4l2_test
  SOURCES v4l2_test.cpp
  LIBS rig_drivers_fake rig_drivers_v4l2)
rig_add_test(drivers_gear360_protocol_test
  SOURCES gear360_protocol_test.cpp
  LIBS rig_drivers_gear360)
# The demuxer's libFuzzer target needs clang; a short run is a test labelled "fuzz".
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # The demuxer source is compiled in, so the fuzzer sees its coverage.
  add_executable(fuzz_chunk_demuxer fuzz_chunk_demuxer.cpp
    ${CMAKE_SOURCE_DIR}/drivers/gear360/chunk_demuxer.cpp)
  target_compile_options(fuzz_chunk_demuxer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_chunk_demuxer PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME fuzz_chunk_demuxer COMMAND fuzz_chunk_demuxer -runs=200000 -max_len=20000)
  set_tests_properties(fuzz_chunk_demuxer PROPERTIES LABELS fuzz)
endif()
rig_add_test(drivers_gear360_camera_test
  SOURCES gear360_camera_test.cpp hevc_test_clip.cpp
  LIBS rig_drivers_fake rig_drivers_gear360 rig_drivers_hevc PkgConfig::LIBAV)
rig_add_test(drivers_usb_test
  SOURCES usb_test.cpp
  LIBS rig_drivers_usb rig_drivers_gear360)
rig_add_test(drivers_cli_test
  SOURCES cli_test.cpp
  LIBS nlohmann_json::nlohmann_json opencv_imgcodecs rig_test_support)
add_dependencies(drivers_cli_test rig)
