# The test figures.demo_blocks: regenerates the demo's README fragments into OUTPUT_DIR (no
# plots) and compares them with the blocks of DOCUMENT, exactly but for the stamp line.
#
#   cmake -DCOMPARISON=<paper_comparison> -DOUTPUT_DIR=<dir> -DSOURCE_DIR=<quadctl source>
#         -DTOOLCHAIN=<compiler, build type> -DDOCUMENT=<README.md> -P check_demo_blocks.cmake
cmake_minimum_required(VERSION 3.25)  # cmake -P: the policies of this CMake
set(here "${CMAKE_CURRENT_LIST_DIR}")
execute_process(
  COMMAND
    "${CMAKE_COMMAND}" "-DCOMPARISON=${COMPARISON}" "-DOUTPUT_DIR=${OUTPUT_DIR}"
    "-DSOURCE_DIR=${SOURCE_DIR}" "-DTOOLCHAIN=${TOOLCHAIN}" "-DBY=figures.demo_blocks" -DPLOTS=OFF
    -P "${here}/../../examples/run_demo.cmake"
  RESULT_VARIABLE rc
  OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "figures: paper_comparison failed (see above)")
endif()
execute_process(
  COMMAND
    "${CMAKE_COMMAND}" "-DDOCUMENT=${DOCUMENT}"
    "-DFRAGMENTS=${OUTPUT_DIR}/readme-demo-table.md|${OUTPUT_DIR}/readme-demo-claims.md|${OUTPUT_DIR}/readme-demo-studies.md|${OUTPUT_DIR}/readme-demo-robustness.md"
    "-DFIX=`cmake --build build/demo --target update_readme_figures`" -P
    "${here}/../../cmake/figures/check_blocks.cmake"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "figures: the README's demo blocks do not match the demo's output")
endif()
