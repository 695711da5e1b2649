# Tests of the near-field light, illumination maps and sphere insertion.
rig_add_test(envlight_tests
  SOURCES fast_angles_test.cpp nearest_fill_test.cpp near_field_light_test.cpp
          sh_irradiance_test.cpp map_sampling_test.cpp sphere_insert_test.cpp cli_test.cpp
  LIBS rig_envlight rig_insert rig_test_support)
