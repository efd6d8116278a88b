# A downstream project that uses the installed quadctl package.
cmake_minimum_required(VERSION 3.25)
project(quadctl_find_package_consumer LANGUAGES CXX)

find_package(quadctl CONFIG REQUIRED)

# Make sure the package came from the prefix the test installed into, in the right version.
if(DEFINED QUADCTL_EXPECTED_PREFIX)
  file(REAL_PATH "${quadctl_DIR}" found_dir)
  file(REAL_PATH "${QUADCTL_EXPECTED_PREFIX}" expected_prefix)
  string(FIND "${found_dir}" "${expected_prefix}/" pos)
  if(NOT pos EQUAL 0)
    message(FATAL_ERROR "quadctl found in ${found_dir}, not under ${expected_prefix}")
  endif()
endif()
if(DEFINED QUADCTL_EXPECTED_VERSION AND NOT quadctl_VERSION VERSION_EQUAL QUADCTL_EXPECTED_VERSION)
  message(FATAL_ERROR "quadctl ${quadctl_VERSION} found, ${QUADCTL_EXPECTED_VERSION} expected")
endif()

add_executable(consumer_app main.cpp)
target_link_libraries(consumer_app PRIVATE quadctl::quadctl)
