# Tests of pipeline/depth on ray-traced pairs with known depth, and on lrg360 when present.
rig_add_test(depth_tests
  SOURCES depth_test.cpp depth_fill_test.cpp depth_preview_test.cpp speckles_test.cpp synthetic_pair.cpp
          cli_test.cpp
  LIBS rig_depth rig_eval rig_test_support)
add_dependencies(depth_tests rig)  # the CLI tests run the built rig
# Two full-size scenes, both matchers: a few seconds here, far more under the sanitizers.
rig_add_test(depth_lrg360_tests
  SOURCES depth_lrg360_test.cpp
  LIBS rig_depth rig_eval
  LABELS slow)
