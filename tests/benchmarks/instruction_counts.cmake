# Writes readme-bench-instructions.md: the instructions per controller step that callgrind
# counted (`bench_quadctl --count-instructions` under valgrind, one dump per controller), beside
# the issue's speed figures for comparison. Instruction counts do not depend on the machine's
# load, unlike the times.
#
#   cmake -DDUMPS=<callgrind out file prefix> -DSTEPS=<steps per dump> -DOUT_DIR=<dir>
#         -DSOURCE_DIR=<quadctl source> -DTOOLCHAIN=<compiler, build type>
#         -P instruction_counts.cmake
cmake_minimum_required(VERSION 3.25)  # cmake -P: the policies of this CMake
include("${CMAKE_CURRENT_LIST_DIR}/../../cmake/figures/QuadctlFigures.cmake")

foreach(var DUMPS STEPS OUT_DIR SOURCE_DIR TOOLCHAIN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "instruction_counts.cmake: -D${var}=... is required")
  endif()
endforeach()

file(GLOB dumps "${DUMPS}.*")
list(SORT dumps COMPARE NATURAL)
set(rows "")
set(found 0)
foreach(dump IN LISTS dumps)
  file(STRINGS "${dump}" desc REGEX "^desc: Trigger: Client Request: ")
  file(STRINGS "${dump}" totals REGEX "^totals: [0-9]+$")
  if(NOT desc OR NOT totals)
    continue()
  endif()
  string(REGEX REPLACE "^desc: Trigger: Client Request: " "" name "${desc}")
  string(REGEX REPLACE "^totals: " "" total "${totals}")
  # Rounded to the nearest instruction per step.
  math(EXPR per_step "(${total} + ${STEPS} / 2) / ${STEPS}")
  quadctl_figures_thousands(per_step_text ${per_step})
  string(APPEND rows "| `${name}` | ${per_step_text} |\n")
  math(EXPR found "${found} + 1")
endforeach()
if(found EQUAL 0)
  message(FATAL_ERROR "instruction_counts.cmake: no callgrind dump named ${DUMPS}.N with a client "
                      "request (did `bench_quadctl --count-instructions` run under callgrind?)")
endif()

set(body "| controller step (circle2160 data, ${STEPS} steps) | instructions per step |\n")
string(APPEND body "|---|---:|\n${rows}")
quadctl_figures_stamp(stamp SOURCE_DIR "${SOURCE_DIR}" BY "`cmake --workflow --preset bench` (callgrind)"
                      TOOLCHAIN "${TOOLCHAIN}")
quadctl_figures_write_fragment("${OUT_DIR}/readme-bench-instructions.md" "${body}" "${stamp}")
message(STATUS "instruction counts: ${OUT_DIR}/readme-bench-instructions.md")
