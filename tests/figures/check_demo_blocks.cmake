# The test figures.demo_blocks: regenerates the demo's README fragments into OUTPUT_DIR (no
# plots), checks that the Monte Carlo campaign's data files and figure commands are there, and
# compares the fragments with the blocks of DOCUMENT, exactly but for the stamp line.
#
#   cmake -DCOMPARISON=<paper_comparison> -DOUTPUT_DIR=<dir> -DSOURCE_DIR=<quadctl source>
#         -DTOOLCHAIN=<compiler, build type> -DDOCUMENT=<README.md> -P check_demo_blocks.cmake
cmake_minimum_required(VERSION 3.25)  # cmake -P: the policies of this CMake
set(here "${CMAKE_CURRENT_LIST_DIR}")
# No output of an earlier run may stand in for this one's.
file(GLOB stale "${OUTPUT_DIR}/readme-*.md")
file(REMOVE_RECURSE "${OUTPUT_DIR}/campaign" "${OUTPUT_DIR}/plots.gp" ${stale})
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
# The Monte Carlo campaign's data and the commands of its two figures.
set(missing "")
foreach(f campaign/campaign.json campaign/summary.json campaign/summary.md
          campaign/monte_carlo.gp campaign/divergence_rotor_lag.dat
          campaign/cdf_st-backstepping.dat campaign/cdf_st-backstepping+integral.dat
          campaign/cdf_saa-pd.dat campaign/cdf_saa-pd+integral.dat campaign/cdf_geometric.dat
          campaign/cdf_st-so3.dat campaign/cdf_st-so3+integral.dat)
  if(NOT EXISTS "${OUTPUT_DIR}/${f}")
    list(APPEND missing "${f}")
  endif()
endforeach()
file(READ "${OUTPUT_DIR}/plots.gp" plots)
foreach(png campaign_steady_rms_cdf.png campaign_divergence_vs_rotor_lag.png)
  string(FIND "${plots}" "set output '${png}'" at)
  if(at EQUAL -1)
    list(APPEND missing "plots.gp: ${png}")
  endif()
endforeach()
if(missing)
  string(REPLACE ";" ", " missing "${missing}")
  message(FATAL_ERROR "figures: the demo did not write its campaign outputs: ${missing}")
endif()
execute_process(
  COMMAND
    "${CMAKE_COMMAND}" "-DDOCUMENT=${DOCUMENT}"
    "-DFRAGMENTS=${OUTPUT_DIR}/readme-demo-table.md|${OUTPUT_DIR}/readme-demo-claims.md|${OUTPUT_DIR}/readme-demo-studies.md|${OUTPUT_DIR}/readme-demo-robustness.md|${OUTPUT_DIR}/readme-demo-campaign.md"
    "-DFIX=`cmake --build build/demo --target update_readme_figures`" -P
    "${here}/../../cmake/figures/check_blocks.cmake"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "figures: the README's demo blocks do not match the demo's output")
endif()
