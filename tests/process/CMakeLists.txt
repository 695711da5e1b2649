rig_add_test(process_tests
  SOURCES process_test.cpp process_cli_test.cpp lrg360_process_test.cpp
  LIBS rig_process rig_rnnet_shipped rig_test_rooms rig_eval rig_test_support
    nlohmann_json::nlohmann_json)
add_dependencies(process_tests rig)
