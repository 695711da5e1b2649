# Tests of the shading stage: normals from depth, SH and exact sums, the fast shading map.
rig_add_test(shading_tests
  SOURCES sh_exact_test.cpp shading_map_test.cpp floor_reflection_test.cpp
  LIBS rig_shading rig_synth)
