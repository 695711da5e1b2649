rig_add_test(core_tests
  SOURCES equirect_test.cpp stereo_geometry_test.cpp rotate_test.cpp image_io_test.cpp
          color_test.cpp point_cloud_test.cpp normal_codec_test.cpp checksum_test.cpp depth_normals_test.cpp parallel_for_test.cpp atomic_folder_test.cpp
          short_number_test.cpp
  LIBS rig_core)
