# install(EXPORT) with a Config file and an ARCH_INDEPENDENT version file, so that
# find_package(quadctl CONFIG) + target_link_libraries(app PRIVATE quadctl::quadctl) works (and
# quadctl::c_api for the C API).
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)

set(QUADCTL_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/quadctl")

# The headers, among them the C API's include/quadctl/c/quadctl_c.h; its implementation file goes
# to <datadir>/quadctl/src, where the exported quadctl::c_api target points.
install(DIRECTORY include/quadctl DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(FILES src/quadctl_c.cpp DESTINATION "${CMAKE_INSTALL_DATADIR}/quadctl/src")
install(TARGETS quadctl quadctl_c_api EXPORT quadctlTargets)
install(
  EXPORT quadctlTargets
  NAMESPACE quadctl::
  DESTINATION "${QUADCTL_CMAKE_DIR}")

configure_package_config_file(
  "${CMAKE_CURRENT_SOURCE_DIR}/cmake/quadctlConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/quadctlConfig.cmake"
  INSTALL_DESTINATION "${QUADCTL_CMAKE_DIR}")
write_basic_package_version_file(
  "${CMAKE_CURRENT_BINARY_DIR}/quadctlConfigVersion.cmake"
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/quadctlConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/quadctlConfigVersion.cmake"
        DESTINATION "${QUADCTL_CMAKE_DIR}")
install(FILES LICENSE DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/quadctl")
