# A downstream project that vendors the quadctl source tree with add_subdirectory().
cmake_minimum_required(VERSION 3.25)
project(quadctl_add_subdirectory_consumer LANGUAGES CXX)

set(QUADCTL_SOURCE_DIR "" CACHE PATH "quadctl source tree")
if(NOT EXISTS "${QUADCTL_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "set QUADCTL_SOURCE_DIR to the quadctl source tree")
endif()
add_subdirectory("${QUADCTL_SOURCE_DIR}" quadctl)

# As a subproject quadctl must bring only the library: no tests, examples or install rules.
foreach(target IN ITEMS quadctl_tests quadctl_warnings)
  if(TARGET ${target})
    message(FATAL_ERROR "quadctl as a subproject defined its own target '${target}'")
  endif()
endforeach()
if(NOT TARGET quadctl::quadctl)
  message(FATAL_ERROR "quadctl::quadctl is not defined")
endif()

add_executable(consumer_app main.cpp)
target_link_libraries(consumer_app PRIVATE quadctl::quadctl)
target_compile_features(consumer_app PRIVATE cxx_std_17)
# The headers are not SYSTEM here: a user's ordinary warning set must stay quiet.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer_app PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
