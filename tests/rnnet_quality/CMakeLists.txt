# RN-Net training-side tests: the depth-normal input, `rig rnnet` command line, finding the
# shipped model, and the quality of the shipped models on lrg360 (float vs int8; skips without
# ../shared/data).
rig_add_test(rnnet_input_tests
  SOURCES depth_normals_test.cpp cli_test.cpp shipped_model_test.cpp
  LIBS rig_rnnet rig_rnnet_shipped rig_core nlohmann_json::nlohmann_json rig_test_support)
target_compile_definitions(rnnet_input_tests PRIVATE
  RIG_RNNET_QUALITY_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

rig_add_test(rnnet_shipped_quality_tests
  SOURCES shipped_quality_test.cpp
  LIBS rig_rnnet rig_eval rig_core
  LABELS slow)
target_link_libraries(rnnet_shipped_quality_tests PRIVATE rig_shipped_models)

# The training data's augmentations (tools/rnnet/test_dataset.py), checkpoint averaging, model
# import, the training objective (--normal-weight) and decoder ensembles, label "training": only where
# Python with torch is installed (the training tools' own dependency, not the firmware's).
find_program(RIG_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RIG_PYTHON3 AND NOT CMAKE_CROSSCOMPILING)
  # The scores' means over rooms need Python alone.
  add_test(NAME RnnetTraining.MeanScores
    COMMAND ${RIG_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/rnnet/test_mean_scores.py)
  set_tests_properties(RnnetTraining.MeanScores PROPERTIES LABELS training)
  execute_process(COMMAND ${RIG_PYTHON3} -c "import torch, cv2, numpy" RESULT_VARIABLE rig_torch_missing
    OUTPUT_QUIET ERROR_QUIET)
  if(rig_torch_missing EQUAL 0)
    add_test(NAME RnnetTraining.DatasetAugmentations
      COMMAND ${RIG_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/rnnet/test_dataset.py)
    set_tests_properties(RnnetTraining.DatasetAugmentations PROPERTIES LABELS training)
    add_test(NAME RnnetTraining.AverageCheckpoints
      COMMAND ${RIG_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/rnnet/test_average_checkpoints.py)
    set_tests_properties(RnnetTraining.AverageCheckpoints PROPERTIES LABELS training)
    add_test(NAME RnnetTraining.ImportModel
      COMMAND ${RIG_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/rnnet/test_import_model.py)
    set_tests_properties(RnnetTraining.ImportModel PROPERTIES LABELS training)
    add_test(NAME RnnetTraining.TrainingLoss
      COMMAND ${RIG_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/rnnet/test_train_loss.py)
    set_tests_properties(RnnetTraining.TrainingLoss PROPERTIES LABELS training)
    add_test(NAME RnnetTraining.MergeReflectance
      COMMAND ${RIG_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/rnnet/test_merge_reflectance.py)
    set_tests_properties(RnnetTraining.MergeReflectance PROPERTIES LABELS training)
  endif()
endif()
