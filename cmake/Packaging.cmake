# CPack settings of the rig .deb (amd64 natively, arm64 when cross-built): `cpack -G DEB`.
#
# The package holds rig (and rigd, rigctl once firmware/rigd builds them), the RN-Net models
# under /usr/share/rig/models, the systemd unit, the udev rules and the default configuration
# /etc/rig/rigd.conf (a conffile); postinst creates the rigd system user. See docs/arm64.md.
set(rig_packaging_dir "${CMAKE_CURRENT_LIST_DIR}/../packaging")

# The daemon's files only make sense with the daemon: a tree where firmware/rigd is not built
# yet still packages the rig tool and the models (the test then skips the unit checks).
if(TARGET rigd)
  install(FILES "${rig_packaging_dir}/rigd.service" DESTINATION lib/systemd/system)
  # The model it names comes from cmake/ShippedModels.cmake.
  configure_file("${rig_packaging_dir}/rigd.conf.in" "${CMAKE_BINARY_DIR}/packaging/rigd.conf" @ONLY)
  install(FILES "${CMAKE_BINARY_DIR}/packaging/rigd.conf" DESTINATION /etc/rig)
  set(rig_conffiles "/etc/rig/rigd.conf\n")
else()
  message(STATUS "packaging: no rigd target, the .deb has no daemon, unit or configuration")
  set(rig_conffiles "")
endif()
install(FILES "${rig_packaging_dir}/60-rig.rules" DESTINATION lib/udev/rules.d)
install(FILES "${CMAKE_CURRENT_LIST_DIR}/../README.md" "${CMAKE_CURRENT_LIST_DIR}/../docs/arm64.md"
        DESTINATION share/doc/rig)

# dpkg wants a conffiles entry per file under /etc; an empty file is allowed.
file(WRITE "${CMAKE_BINARY_DIR}/packaging/conffiles" "${rig_conffiles}")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rig)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "360 stereo rig firmware <rig@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "360° stereo capture rig: rig tool, rigd daemon, RN-Net models")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "Drives two Samsung Gear 360 cameras, captures synchronized pairs on a button press and "
       "turns them into depth, normals, reflectance, shading and a near-field lighting model.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${rig_packaging_dir}/postinst" "${rig_packaging_dir}/prerm" "${rig_packaging_dir}/postrm"
    "${CMAKE_BINARY_DIR}/packaging/conffiles")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# postinst needs adduser; the rest comes from the binaries' shared libraries.
set(rig_package_depends "adduser")
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  else()
    message(FATAL_ERROR "packaging: no Debian architecture for ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
  # dpkg-shlibdeps needs the target's dpkg database, which a sysroot unpacked with dpkg -x has
  # not, so the list is written out: the amd64 package's generated Depends, by package name
  # (tests/packaging checks that the two agree).
  file(STRINGS "${rig_packaging_dir}/arm64-depends.txt" rig_arm64_depends REGEX "^[^#]")
  list(JOIN rig_arm64_depends ", " rig_arm64_depends)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "${rig_package_depends}, ${rig_arm64_depends}")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "${rig_package_depends}")
endif()

include(CPack)
