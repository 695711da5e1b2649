# Device drivers behind small interfaces, and their fakes. Only these libraries link libusb,
# libv4l2 or libgpiod; their headers never include those libraries' headers.

# The interfaces and what every driver shares (frames, clock, log).
add_library(rig_drivers STATIC
  camera_json.cpp
  camera_selector.cpp
  clock.cpp
  frame.cpp
  frame_pairing.cpp
  interfaces.cpp
  log.cpp
)
target_link_libraries(rig_drivers PUBLIC opencv_core nlohmann_json::nlohmann_json)

add_library(rig_drivers_gpio STATIC
  gpio/button_debouncer.cpp
  gpio/gpio_button.cpp
  gpio/gpio_led.cpp
  gpio/gpiod_line.cpp
)
target_link_libraries(rig_drivers_gpio PUBLIC rig_drivers Threads::Threads PRIVATE PkgConfig::LIBGPIOD)

add_library(rig_drivers_v4l2 STATIC
  v4l2/real_v4l2_system.cpp
  v4l2/v4l2_camera.cpp
)
target_link_libraries(rig_drivers_v4l2 PUBLIC rig_drivers PRIVATE opencv_imgcodecs opencv_imgproc
  PkgConfig::LIBV4L2)

add_library(rig_drivers_usb STATIC
  usb/libusb_bus.cpp
)
target_link_libraries(rig_drivers_usb PUBLIC rig_drivers Threads::Threads PRIVATE PkgConfig::LIBUSB)

# Samsung Gear 360 (2017): protocol framing, the stream demuxer, the camera over USB.
add_library(rig_drivers_gear360 STATIC
  gear360/chunk_demuxer.cpp
  gear360/gear360_camera.cpp
  gear360/protocol.cpp
)
target_link_libraries(rig_drivers_gear360 PUBLIC rig_drivers)

# HEVC decoding of the Gear 360 stream (libavcodec).
add_library(rig_drivers_hevc STATIC
  gear360/hevc_decoder.cpp
)
target_link_libraries(rig_drivers_hevc PUBLIC rig_drivers PRIVATE PkgConfig::LIBAV)

# The recording format (drivers/RECORDING.md).
add_library(rig_drivers_recording STATIC
  recording/recording.cpp
)
target_link_libraries(rig_drivers_recording PUBLIC rig_drivers opencv_imgcodecs opencv_imgproc
  PRIVATE nlohmann_json::nlohmann_json)

add_library(rig_drivers_fake STATIC
  fake/fake_gpio.cpp
  fake/fake_usb_bus.cpp
  fake/fake_v4l2.cpp
  fake/recording_led.cpp
  fake/replay_camera.cpp
  fake/scripted_button.cpp
  fake/simulated_gear360.cpp
  fake/synthetic_session.cpp
)
target_link_libraries(rig_drivers_fake PUBLIC rig_drivers rig_drivers_gpio rig_drivers_recording
  rig_drivers_v4l2 rig_drivers_gear360)

# The storage medium (drivers/filesystem.h): the real POSIX calls and a small fallible fake disk.
add_library(rig_drivers_filesystem STATIC posix_filesystem.cpp)
add_library(rig_drivers_filesystem_fake STATIC fake/fake_filesystem.cpp)
target_link_libraries(rig_drivers_filesystem_fake PUBLIC rig_drivers_filesystem)

# The real camera a selector names (rig's capture commands and rigd's live rig).
add_library(rig_drivers_live STATIC live_camera.cpp)
target_link_libraries(rig_drivers_live PUBLIC rig_drivers PRIVATE rig_drivers_gear360
  rig_drivers_hevc rig_drivers_usb rig_drivers_v4l2)
