include(GoogleTest)

# Unit and closed-loop tests: every tests/unit/*.cpp goes into one GoogleTest binary.
file(GLOB QUADCTL_UNIT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp")
add_executable(quadctl_tests ${QUADCTL_UNIT_TEST_SOURCES})
target_link_libraries(quadctl_tests PRIVATE quadctl::quadctl quadctl_warnings GTest::gtest_main)
target_include_directories(quadctl_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(quadctl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Further suites, each in its own folder with its own CMakeLists.txt. (The libFuzzer target is
# not a ctest suite: it needs clang and runs by time, see tests/fuzz/run_fuzz.sh.)
foreach(suite consumer cli flight embedded figures c_api monte_carlo)
  if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt")
    message(FATAL_ERROR "quadctl: test suite '${suite}' has no CMakeLists.txt")
  endif()
  add_subdirectory(${suite})
endforeach()

# The layers of docs/architecture.md A1: every #include points to its own layer or above.
add_test(NAME architecture.layers
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.cmake)
set_tests_properties(architecture.layers PROPERTIES LABELS architecture)

# clang-format on every C and C++ file (skipped where clang-format is missing).
add_test(NAME format.clang_format
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.cmake)
set_tests_properties(format.clang_format PROPERTIES LABELS format SKIP_RETURN_CODE 77)
