# Runs the Cortex-M4F check (cortex_m4_build.sh) and, when it passes, writes the README's
# figure block readme-embedded-sizes.md and docs/c-api.md's block readme-embedded-c-api-sizes.md
# into OUT_DIR from what the check measured, stamped with the commit and the cross toolchain.
# Used by the ctest test embedded.cortex_m4f_float_controller and by the demo build's
# update_readme_figures.
#
#   cmake -DSOURCE_DIR=<quadctl source> -DOUT_DIR=<build folder> -DEIGEN_DIRS=<dirs, ':'-separated>
#         [-DBUDGET=<bytes>] [-DC_API_BUDGET=<bytes>] [-DBY=<producer>] -P cortex_m4_check.cmake
#
# Environment: ARM_CXX, as for cortex_m4_build.sh. A missing toolchain prints a line starting
# with "SKIP:" (ctest SKIP_REGULAR_EXPRESSION) and leaves no fragment.
cmake_minimum_required(VERSION 3.25)  # cmake -P: the policies of this CMake
include("${CMAKE_CURRENT_LIST_DIR}/../../cmake/figures/QuadctlFigures.cmake")

foreach(var SOURCE_DIR OUT_DIR EIGEN_DIRS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cortex_m4_check.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED BUDGET)
  set(BUDGET 16384)
endif()
if(NOT DEFINED C_API_BUDGET)
  set(C_API_BUDGET 49152)
endif()
if(NOT DEFINED BY)
  set(BY "the Cortex-M4F check (`ctest -L embedded`)")
endif()

set(fragment "${OUT_DIR}/readme-embedded-sizes.md")
set(c_api_fragment "${OUT_DIR}/readme-embedded-c-api-sizes.md")
file(REMOVE "${fragment}" "${c_api_fragment}")
file(MAKE_DIRECTORY "${OUT_DIR}")
execute_process(
  COMMAND sh "${CMAKE_CURRENT_LIST_DIR}/cortex_m4_build.sh" "${SOURCE_DIR}" "${OUT_DIR}"
          "${EIGEN_DIRS}" "${BUDGET}" "${C_API_BUDGET}"
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE log
  ERROR_VARIABLE log)
file(WRITE "${OUT_DIR}/check.log" "${log}")
quadctl_figures_print("${log}")
if(rc EQUAL 77)
  return()  # the script said "SKIP: ..."
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "embedded: the Cortex-M4F check failed (exit ${rc}); see above or ${OUT_DIR}/check.log")
endif()

# What the check measured (its SUMMARY line) and its verdict on double precision.
if(NOT log MATCHES "SUMMARY: image \\.text = ([0-9]+) bytes; controller code = ([0-9]+) bytes \\(of which CascadeController members ([0-9]+)\\); library \\+ startup = ([0-9]+) bytes")
  message(FATAL_ERROR "embedded: no SUMMARY line in the output of cortex_m4_build.sh")
endif()
set(text_total ${CMAKE_MATCH_1})
set(controller ${CMAKE_MATCH_2})
set(members ${CMAKE_MATCH_3})
set(library ${CMAKE_MATCH_4})
if(log MATCHES "\nok: no double-precision soft-float helper")
  set(doubles "**none**")
elseif(log MATCHES "\nFAIL: double-precision soft-float helpers referenced")
  set(doubles "**some** (the check fails)")
else()
  message(FATAL_ERROR "embedded: no verdict on double-precision helpers in the output")
endif()
if(NOT log MATCHES "== ([^\n]*g\\+\\+[^\n]*)\n")
  message(FATAL_ERROR "embedded: no compiler version line in the output")
endif()
set(compiler "${CMAKE_MATCH_1}")

foreach(v text_total controller members library)
  quadctl_figures_thousands(${v} ${${v}})
endforeach()
set(body "| Cortex-M4F image of a float `StateTransformationController` (`-Os`) | bytes |
|---|---:|
| controller code: quadctl, Eigen and the calling loop | ${controller} |
| of which `CascadeController` members | ${members} |
| libm, libc (newlib-nano) and startup | ${library} |
| image `.text` | ${text_total} |

Double-precision soft-float helpers (`__aeabi_d*`, `*2d`, `*df*`) referenced: ${doubles}.
")
quadctl_figures_stamp(stamp SOURCE_DIR "${SOURCE_DIR}" BY "${BY}" TOOLCHAIN "${compiler}, -Os")
quadctl_figures_write_fragment("${fragment}" "${body}" "${stamp}")
message(STATUS "embedded: wrote ${fragment}")

# The C API images (docs/c-api.md): every kind, and the state transformation alone.
foreach(image IN ITEMS c_api_firmware c_api_firmware_st)
  if(NOT log MATCHES "SUMMARY-C-API ${image}: image \\.text = ([0-9]+) bytes; C API code = ([0-9]+) bytes; firmware example = ([0-9]+) bytes; test loop and startup = ([0-9]+) bytes; library = ([0-9]+) bytes; RAM \\.data \\+ \\.bss = ([0-9]+) bytes")
    message(FATAL_ERROR "embedded: no SUMMARY-C-API line for ${image} in the output of cortex_m4_build.sh")
  endif()
  set(i 1)
  foreach(v text c_api firmware loop library ram)
    quadctl_figures_thousands(${image}_${v} ${CMAKE_MATCH_${i}})
    math(EXPR i "${i} + 1")
  endforeach()
  foreach(verdict IN ITEMS "no double-precision soft-float helper" "no heap" "no exception or RTTI")
    if(NOT log MATCHES "\nok: ${image}: ${verdict}")
      message(FATAL_ERROR "embedded: ${image}: no verdict '${verdict}' in the output")
    endif()
  endforeach()
endforeach()
set(a c_api_firmware)
set(b c_api_firmware_st)
# The storage size as the header defines it (the RAM row names it).
file(STRINGS "${SOURCE_DIR}/include/quadctl/c/quadctl_c.h" storage_line
     REGEX "^#define QUADCTL_CONTROLLER_STORAGE_SIZE [0-9]+")
if(NOT storage_line MATCHES "([0-9]+)$")
  message(FATAL_ERROR "embedded: no QUADCTL_CONTROLLER_STORAGE_SIZE in quadctl_c.h")
endif()
quadctl_figures_thousands(storage ${CMAKE_MATCH_1})
set(c_api_body "| Cortex-M4F image of the C API with the firmware example (`-Os`), bytes | every kind | state transformation only |
|---|---:|---:|
| C API code: `src/quadctl_c.cpp` (quadctl, Eigen) | ${${a}_c_api} | ${${b}_c_api} |
| firmware example: `examples/firmware` | ${${a}_firmware} | ${${b}_firmware} |
| test loop and startup: `tests/embedded/c_api_firmware.c` | ${${a}_loop} | ${${b}_loop} |
| libm, libc (newlib-nano) | ${${a}_library} | ${${b}_library} |
| image `.text` (code and constants) | ${${a}_text} | ${${b}_text} |
| RAM `.data` + `.bss` (of which the controller storage ${storage}) | ${${a}_ram} | ${${b}_ram} |

Referenced in either image: double-precision soft-float helpers, heap functions (`malloc`, `free`, `_sbrk`, `operator new`/`delete`), exception or RTTI machinery (`__cxa_*`, `_Unwind_*`, personality routines, typeinfo): **none**.
")
quadctl_figures_write_fragment("${c_api_fragment}" "${c_api_body}" "${stamp}")
message(STATUS "embedded: wrote ${c_api_fragment}")
