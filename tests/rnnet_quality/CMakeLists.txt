# RN-Net training-side tests: the depth-normal input, `rig rnnet` command line, and the quality
# of the shipped models on lrg360 (float vs int8; skips without ../shared/data).
rig_add_test(rnnet_input_tests
  SOURCES depth_normals_test.cpp cli_test.cpp
  LIBS rig_rnnet rig_core nlohmann_json::nlohmann_json rig_test_support)
target_compile_definitions(rnnet_input_tests PRIVATE RIG_MODELS_DIR="${CMAKE_SOURCE_DIR}/models"
  RIG_RNNET_QUALITY_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

rig_add_test(rnnet_shipped_quality_tests
  SOURCES shipped_quality_test.cpp
  LIBS rig_rnnet rig_eval rig_core
  LABELS slow)
target_compile_definitions(rnnet_shipped_quality_tests PRIVATE
  RIG_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
