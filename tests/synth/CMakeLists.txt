# Tests of `rig synth`: determinism, physical consistency, stereo warp, probes, fisheye, bad input.
rig_add_test(synth_tests
  SOURCES synth_test.cpp warp_test.cpp fisheye_test.cpp cli_test.cpp room_style_test.cpp
    specular_finish_test.cpp glossy_lights_test.cpp sunlight_test.cpp
    dark_floor_test.cpp
  LIBS rig_synth rig_core rig_test_support)
add_dependencies(synth_tests rig)
rig_add_test(synth_slow_tests SOURCES warp_slow_test.cpp LIBS rig_synth rig_core LABELS slow)
