# Storage tests: the capture store on the real file system and the fake disk, kill -9, tmpfs.
rig_add_test(storage_test SOURCES capture_store_test.cpp verify_test.cpp fault_test.cpp
  durability_order_test.cpp
  LIBS rig_storage rig_drivers_filesystem_fake)

# The kill -9 test runs this helper and kills it at random moments.
add_executable(storage_crash_helper crash_helper.cpp)
target_link_libraries(storage_crash_helper PRIVATE rig_storage)
rig_add_test(storage_crash_test SOURCES crash_test.cpp LIBS rig_storage rig_test_support)
target_compile_definitions(storage_crash_test PRIVATE
  STORAGE_CRASH_HELPER="$<TARGET_FILE:storage_crash_helper>")
add_dependencies(storage_crash_test storage_crash_helper)

rig_add_test(storage_tmpfs_test SOURCES tmpfs_test.cpp LIBS rig_storage)
