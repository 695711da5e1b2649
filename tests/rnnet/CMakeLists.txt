# RN-Net runtime tests: golden float vs PyTorch, fixed-point arithmetic, kernel bit-exactness,
# model-file robustness, quantization error; the trained-model quality check skips until
# a trained model is shipped.
rig_add_test(rnnet_tests
  SOURCES golden_test.cpp fixed_point_test.cpp kernel_test.cpp model_file_test.cpp quantize_test.cpp ops_test.cpp
  LIBS rig_rnnet rig_core nlohmann_json::nlohmann_json)
target_compile_definitions(rnnet_tests PRIVATE
  RIG_RNNET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Needs trained weights (models/rnnet) and ../shared/data; skips otherwise. Full-size runs.
rig_add_test(rnnet_quality_tests
  SOURCES quality_test.cpp
  LIBS rig_rnnet rig_eval nlohmann_json::nlohmann_json
  LABELS slow)
target_compile_definitions(rnnet_quality_tests PRIVATE
  RIG_RNNET_MODEL_DIR="${CMAKE_SOURCE_DIR}/models/rnnet")
