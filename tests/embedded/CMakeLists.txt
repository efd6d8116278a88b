# Cortex-M4F cross-build check: a float StateTransformationController and the rotor map,
# compiled with arm-none-eabi-g++ for -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard,
# linked into a bare-metal image; fails when a double-precision helper is linked or the
# controller code exceeds the budget. Then the C API (src/quadctl_c.cpp) with the firmware
# example (examples/firmware, C99 with arm-none-eabi-gcc), linked with every controller kind and
# with the state transformation alone; fails on a double helper, any heap function, exception
# or RTTI machinery, or C API code beyond its budget. Skipped (not passed) where the toolchain is
# missing. When it passes, it writes the README's figure block readme-embedded-sizes.md and
# docs/c-api.md's readme-embedded-c-api-sizes.md into its build folder (cortex_m4_check.cmake),
# which figures.embedded_sizes and figures.embedded_c_api_sizes compare with the documents.
find_program(QUADCTL_ARM_CXX arm-none-eabi-g++ DOC "arm-none-eabi-g++ for the Cortex-M4F check")
if(QUADCTL_ARM_CXX)
  set(quadctl_arm_env "ARM_CXX=${QUADCTL_ARM_CXX}")
else()
  message(STATUS "quadctl: arm-none-eabi-g++ not found; the embedded test will be skipped")
  set(quadctl_arm_env "ARM_CXX=arm-none-eabi-g++")
endif()
set(QUADCTL_EMBEDDED_TEXT_BUDGET 16384 CACHE STRING
    "Largest controller code size [bytes] the Cortex-M4F check accepts")
set(QUADCTL_EMBEDDED_C_API_TEXT_BUDGET 49152 CACHE STRING
    "Largest C API code size (every controller kind) [bytes] the Cortex-M4F check accepts")

set(quadctl_cortex_m4_dir "${CMAKE_CURRENT_BINARY_DIR}/cortex_m4")
add_test(
  NAME embedded.cortex_m4f_float_controller
  COMMAND
    ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT_DIR=${quadctl_cortex_m4_dir}
    "-DEIGEN_DIRS=$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,:>"
    -DBUDGET=${QUADCTL_EMBEDDED_TEXT_BUDGET} -DC_API_BUDGET=${QUADCTL_EMBEDDED_C_API_TEXT_BUDGET}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m4_check.cmake)
set_tests_properties(
  embedded.cortex_m4f_float_controller
  PROPERTIES LABELS embedded
             SKIP_REGULAR_EXPRESSION "SKIP: "
             FIXTURES_SETUP quadctl_cortex_m4
             TIMEOUT 300
             ENVIRONMENT "${quadctl_arm_env}")

# The sizes it measured against the README's block embedded-sizes, exactly (stamp ignored);
# skipped when the check was skipped. Labelled embedded too, so that excluding the embedded
# tests (as the asan-ubsan preset does) excludes this one.
add_test(
  NAME figures.embedded_sizes
  COMMAND
    ${CMAKE_COMMAND} -DDOCUMENT=${PROJECT_SOURCE_DIR}/README.md
    -DFRAGMENTS=${quadctl_cortex_m4_dir}/readme-embedded-sizes.md -DSKIP_MISSING=ON
    "-DFIX=`cmake --build build/demo --target update_readme_figures`" -P
    ${PROJECT_SOURCE_DIR}/cmake/figures/check_blocks.cmake)
set_tests_properties(
  figures.embedded_sizes
  PROPERTIES LABELS "figures;embedded"
             SKIP_REGULAR_EXPRESSION "SKIP: "
             FIXTURES_REQUIRED quadctl_cortex_m4
             TIMEOUT 60)

# The same for the C API's sizes, against docs/c-api.md's block embedded-c-api-sizes.
add_test(
  NAME figures.embedded_c_api_sizes
  COMMAND
    ${CMAKE_COMMAND} -DDOCUMENT=${PROJECT_SOURCE_DIR}/docs/c-api.md
    -DFRAGMENTS=${quadctl_cortex_m4_dir}/readme-embedded-c-api-sizes.md -DSKIP_MISSING=ON
    "-DFIX=`cmake -DDOCUMENTS=docs/c-api.md -DFRAGMENTS=${quadctl_cortex_m4_dir}/readme-embedded-c-api-sizes.md -P cmake/figures/update_blocks.cmake` (after ctest -L embedded)"
    -P ${PROJECT_SOURCE_DIR}/cmake/figures/check_blocks.cmake)
set_tests_properties(
  figures.embedded_c_api_sizes
  PROPERTIES LABELS "figures;embedded"
             SKIP_REGULAR_EXPRESSION "SKIP: "
             FIXTURES_REQUIRED quadctl_cortex_m4
             TIMEOUT 60)
