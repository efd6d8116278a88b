# C API tests (label c_api): include/quadctl/c/quadctl_c.h and src/quadctl_c.cpp, and the
# firmware example examples/firmware/, on the host.
#   c_api.c99           tests/c_api/test_c_api.c, a C99 program (-Wall -Wextra -Wpedantic
#                       -Werror) linked by the C linker against src/quadctl_c.cpp compiled with
#                       -fno-exceptions -fno-rtti: every kind, hover, NaN, invalid
#                       configurations, NULL pointers, status names, NED/FRD.
#   c_api.header_c89    the header alone, compiled as C89 (-std=c89 -pedantic-errors).
#   c_api.<gtest>       test_c_api_equivalence.cpp (C defaults = C++ defaults, bit-for-bit steps
#                       against the C++ controllers in the "+" and X layouts, measured rotor
#                       speeds, the X layout flying an X-frame rigid body, frames, no heap) and
#                       test_firmware_closed_loop.cpp (the firmware example's self-test, a 2 s
#                       hover and a circle at 500 Hz against the rigid body, ESC telemetry).
#   c_api.x.<gtest>     test_firmware_closed_loop.cpp with the firmware built for an X frame.
# The top project is C++ only; C is enabled here, where it is used (and the C tests are skipped
# with a message when there is no C compiler).
include(CheckLanguage)
check_language(C)
if(CMAKE_C_COMPILER)
  enable_language(C)
else()
  message(STATUS "quadctl: no C compiler found; the C tests of the C API are not built")
endif()

set(quadctl_c_api_source "${PROJECT_SOURCE_DIR}/src/quadctl_c.cpp")
set(quadctl_firmware_dir "${PROJECT_SOURCE_DIR}/examples/firmware")

# The one C++ file, compiled as a firmware compiles it: no exceptions, no RTTI, strict warnings.
add_library(quadctl_c_api_obj OBJECT "${quadctl_c_api_source}")
target_link_libraries(quadctl_c_api_obj PRIVATE quadctl::quadctl quadctl_warnings)
# With the X rotor layout (QUADCTL_LAYOUT_X) of every kind: the default (docs/c-api.md K1).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(quadctl_c_api_obj PRIVATE -fno-exceptions -fno-rtti)
elseif(MSVC)
  target_compile_options(quadctl_c_api_obj PRIVATE /EHs-c- /GR-)
  target_compile_definitions(quadctl_c_api_obj PRIVATE _HAS_EXCEPTIONS=0)
endif()

set(quadctl_c_warnings "")
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(quadctl_c_warnings -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
                         -Wstrict-prototypes)
  if(QUADCTL_STRICT_WARNINGS)
    list(APPEND quadctl_c_warnings -Werror)
  endif()
endif()

# The C++ tests (GoogleTest); the firmware part needs the C compiler.
set(quadctl_c_api_gtest_sources test_c_api_equivalence.cpp)
if(CMAKE_C_COMPILER)
  list(APPEND quadctl_c_api_gtest_sources test_firmware_closed_loop.cpp)
endif()
add_executable(quadctl_c_api_tests ${quadctl_c_api_gtest_sources})
target_link_libraries(quadctl_c_api_tests PRIVATE quadctl_c_api_obj quadctl::quadctl
                                                  quadctl_warnings GTest::gtest_main)
gtest_discover_tests(quadctl_c_api_tests TEST_PREFIX "c_api." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS c_api)

if(NOT CMAKE_C_COMPILER)
  return()
endif()

# The firmware example, as C99.
add_library(quadctl_firmware_example_obj OBJECT "${quadctl_firmware_dir}/firmware_controller.c")
target_include_directories(quadctl_firmware_example_obj PUBLIC "${quadctl_firmware_dir}"
                                                               "${PROJECT_SOURCE_DIR}/include")
set_target_properties(quadctl_firmware_example_obj PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                              C_EXTENSIONS OFF)
target_compile_options(quadctl_firmware_example_obj PRIVATE ${quadctl_c_warnings})
target_link_libraries(quadctl_c_api_tests PRIVATE quadctl_firmware_example_obj)

# The firmware example for an X frame (-DFIRMWARE_LAYOUT=QUADCTL_LAYOUT_X): its closed-loop tests
# again, against an X-frame plant (tests c_api.x.Firmware.*).
add_library(quadctl_firmware_example_x_obj OBJECT "${quadctl_firmware_dir}/firmware_controller.c")
target_include_directories(quadctl_firmware_example_x_obj PUBLIC "${quadctl_firmware_dir}"
                                                                 "${PROJECT_SOURCE_DIR}/include")
target_compile_definitions(quadctl_firmware_example_x_obj PUBLIC FIRMWARE_LAYOUT=QUADCTL_LAYOUT_X)
set_target_properties(quadctl_firmware_example_x_obj PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED
                                                                ON C_EXTENSIONS OFF)
target_compile_options(quadctl_firmware_example_x_obj PRIVATE ${quadctl_c_warnings})
add_executable(quadctl_c_api_firmware_x_tests test_firmware_closed_loop.cpp)
target_link_libraries(
  quadctl_c_api_firmware_x_tests PRIVATE quadctl_firmware_example_x_obj quadctl_c_api_obj
                                         quadctl::quadctl quadctl_warnings GTest::gtest_main)
gtest_discover_tests(quadctl_c_api_firmware_x_tests TEST_PREFIX "c_api.x." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS c_api)

# The test in C, linked by the C linker (the C++ file needs no C++ runtime), with libm.
add_executable(quadctl_c_api_test_c test_c_api.c)
target_include_directories(quadctl_c_api_test_c PRIVATE "${PROJECT_SOURCE_DIR}/include")
set_target_properties(quadctl_c_api_test_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                      C_EXTENSIONS OFF LINKER_LANGUAGE C)
target_compile_options(quadctl_c_api_test_c PRIVATE ${quadctl_c_warnings})
target_link_libraries(quadctl_c_api_test_c PRIVATE quadctl_c_api_obj)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  # The sanitizer runtimes of a C++ object want the C++ driver.
  set_target_properties(quadctl_c_api_test_c PROPERTIES LINKER_LANGUAGE CXX)
endif()
if(UNIX)
  target_link_libraries(quadctl_c_api_test_c PRIVATE m)
endif()
add_test(NAME c_api.c99 COMMAND quadctl_c_api_test_c)
set_tests_properties(c_api.c99 PROPERTIES LABELS c_api TIMEOUT 60 PASS_REGULAR_EXPRESSION
                                          " 0 failures")

# The header alone as C89.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_test(NAME c_api.header_c89
           COMMAND "${CMAKE_C_COMPILER}" -std=c89 -pedantic-errors -Wall -Wextra -Werror
                   -fsyntax-only "-I${PROJECT_SOURCE_DIR}/include"
                   "${CMAKE_CURRENT_SOURCE_DIR}/header_c89.c")
  set_tests_properties(c_api.header_c89 PROPERTIES LABELS c_api TIMEOUT 60)
endif()

# The firmware example's PX4 variant (estimator in NED/FRD), compiled only.
add_library(quadctl_firmware_example_ned_obj OBJECT
            "${quadctl_firmware_dir}/firmware_controller.c")
target_include_directories(quadctl_firmware_example_ned_obj PRIVATE "${quadctl_firmware_dir}"
                                                                    "${PROJECT_SOURCE_DIR}/include")
target_compile_definitions(quadctl_firmware_example_ned_obj PRIVATE FIRMWARE_NED_FRD=1)
set_target_properties(quadctl_firmware_example_ned_obj PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED
                                                                  ON C_EXTENSIONS OFF)
target_compile_options(quadctl_firmware_example_ned_obj PRIVATE ${quadctl_c_warnings})
