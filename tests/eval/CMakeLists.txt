# Tests of `rig eval`: the metrics on constructed cases, layout discovery, the lrg360 reference scores.
rig_add_test(eval_tests
  SOURCES metrics_test.cpp surface_split_test.cpp layout_test.cpp lrg360_test.cpp cli_test.cpp
  LIBS rig_eval rig_core rig_test_support nlohmann_json::nlohmann_json)
