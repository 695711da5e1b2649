# Tests of the reflectance/shading refinement: energy descent, recovery, synth rooms, bad input;
# and of the gloss correction after it (its golden case from tools/shading/fit_gloss_corrector.py)
# and the plane flattening after that (box rooms with known patches, panels and seams).
rig_add_test(refine_tests SOURCES refine_test.cpp gloss_correction_test.cpp plane_flattening_test.cpp
  LIBS rig_refine rig_shading rig_synth rig_eval nlohmann_json::nlohmann_json)
target_compile_definitions(refine_tests PRIVATE
  GLOSS_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/gloss_golden")
