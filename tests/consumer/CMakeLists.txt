# Consumer tests (label "consumer"): quadctl used the two ways a downstream project would.
#   consumer.find_package     fresh configure of the quadctl source tree (tests, examples and
#                             benchmarks off), cmake --install into a prefix under the build
#                             dir, check the installed files (including the ARCH_INDEPENDENT
#                             version file), then configure, build and run find_package/.
#   consumer.add_subdirectory configure, build and run add_subdirectory/, which pulls in the
#                             quadctl source tree with add_subdirectory().
# Both are driven by run_consumer.cmake (a cmake -P script) from an empty work directory.
foreach(mode IN ITEMS find_package add_subdirectory)
  add_test(
    NAME consumer.${mode}
    COMMAND
      "${CMAKE_COMMAND}" "-DMODE=${mode}" "-DQUADCTL_SOURCE_DIR=${quadctl_SOURCE_DIR}"
      "-DQUADCTL_VERSION=${quadctl_VERSION}"
      "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${mode}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}" "-DGENERATOR=${CMAKE_GENERATOR}"
      "-DGENERATOR_PLATFORM=${CMAKE_GENERATOR_PLATFORM}"
      "-DGENERATOR_TOOLSET=${CMAKE_GENERATOR_TOOLSET}" "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
      "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DBUILD_TYPE=$<CONFIG>"
      "-DEXE_SUFFIX=${CMAKE_EXECUTABLE_SUFFIX}" -P "${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake")
  set_tests_properties(consumer.${mode} PROPERTIES LABELS consumer TIMEOUT 600)
endforeach()
