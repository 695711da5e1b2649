# pipeline/normals: guided filter on the equirect grid and Manhattan snapping of noisy normals.
rig_add_test(normals_tests
  SOURCES guided_filter_test.cpp manhattan_test.cpp
  LIBS rig_normals rig_core)
rig_add_test(normals_process_tests
  SOURCES process_normals_test.cpp
  LIBS rig_process rig_test_rooms rig_eval rig_normals rig_core)
