# Tests of the lens model (pipeline/lens) and of calibration/ (rig.yaml).
rig_add_test(calibration_tests
  SOURCES fisheye_lens_test.cpp rig_file_test.cpp stitch_maps_test.cpp
  LIBS rig_calibration rig_synth)
