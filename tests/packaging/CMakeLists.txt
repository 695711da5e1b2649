# The .deb (cmake/Packaging.cmake): built with cpack and checked, then installed in a chroot.
# Label "package": not in the default suite (cpack strips and compresses ~20 MB; the install
# fetches the dependencies from the Debian archive).
if(TARGET rigd)
  set(rig_package_daemon daemon)
else()
  set(rig_package_daemon no-daemon)
endif()
add_test(NAME package_contents
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} ${rig_package_daemon})
add_test(NAME package_install
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_package.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} ${rig_package_daemon})
set_tests_properties(package_contents package_install PROPERTIES LABELS package)
set_tests_properties(package_install PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200)

# The packaged rigd.conf against rigd's own parser and the unit (fast: label unit).
if(TARGET rig_daemon)
  rig_add_test(packaging_config_test SOURCES default_config_test.cpp LIBS rig_daemon)
  target_compile_definitions(packaging_config_test PRIVATE RIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    RIG_PACKAGED_RIGD_CONF="${CMAKE_BINARY_DIR}/packaging/rigd.conf")
endif()
