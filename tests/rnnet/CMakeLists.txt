# RN-Net runtime tests: golden float vs PyTorch, fixed-point arithmetic, kernel bit-exactness,
# model-file robustness, quantization error. The shipped model's quality (int8 vs float on
# lrg360) is tested in tests/rnnet_quality.
rig_add_test(rnnet_tests
  SOURCES golden_test.cpp fixed_point_test.cpp kernel_test.cpp model_file_test.cpp quantize_test.cpp ops_test.cpp run_scaled_test.cpp image_detail_test.cpp
  LIBS rig_rnnet rig_core nlohmann_json::nlohmann_json)
target_compile_definitions(rnnet_tests PRIVATE
  RIG_RNNET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
