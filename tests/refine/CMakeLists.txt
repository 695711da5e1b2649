# Tests of the reflectance/shading refinement: energy descent, recovery, synth rooms, bad input.
rig_add_test(refine_tests SOURCES refine_test.cpp LIBS rig_refine rig_shading rig_synth rig_eval)
