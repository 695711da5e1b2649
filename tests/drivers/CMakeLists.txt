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
