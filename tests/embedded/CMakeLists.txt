# Cortex-M4F cross-build check (issue 5, item 3): a float StateTransformationController and
# the rotor map, compiled with arm-none-eabi-g++ for -mcpu=cortex-m4 -mfpu=fpv4-sp-d16
# -mfloat-abi=hard, linked into a bare-metal image; fails when a double-precision helper is
# linked or the controller code exceeds 16 KiB. Skipped (not passed) where the toolchain is
# missing.
find_program(QUADCTL_ARM_CXX arm-none-eabi-g++ DOC "arm-none-eabi-g++ for the Cortex-M4F check")
if(QUADCTL_ARM_CXX)
  set(quadctl_arm_env "ARM_CXX=${QUADCTL_ARM_CXX}")
else()
  message(STATUS "quadctl: arm-none-eabi-g++ not found; the embedded test will be skipped")
  set(quadctl_arm_env "ARM_CXX=arm-none-eabi-g++")
endif()
set(QUADCTL_EMBEDDED_TEXT_BUDGET 16384 CACHE STRING
    "Largest controller code size [bytes] the Cortex-M4F check accepts")

add_test(
  NAME embedded.cortex_m4f_float_controller
  COMMAND
    sh "${CMAKE_CURRENT_SOURCE_DIR}/cortex_m4_build.sh" "${PROJECT_SOURCE_DIR}"
    "${CMAKE_CURRENT_BINARY_DIR}/cortex_m4"
    "$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,:>"
    "${QUADCTL_EMBEDDED_TEXT_BUDGET}")
set_tests_properties(
  embedded.cortex_m4f_float_controller
  PROPERTIES LABELS embedded SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "${quadctl_arm_env}")
