# Figures from artefacts: the README's measured numbers must be what the code produces now.
#
# figures.demo_blocks       runs paper_comparison into this build folder and compares its
#                           fragments with the README's blocks demo-table, demo-claims,
#                           demo-studies, demo-robustness and demo-campaign (the Monte Carlo
#                           campaign's tables), exactly (the stamp line, which names the commit
#                           and the toolchain, is ignored); it also checks that the campaign's
#                           data files and figure commands were written.
# figures.embedded_sizes    (tests/embedded) the same for the Cortex-M4F sizes, after the
#                           embedded check of this build (fixture quadctl_cortex_m4).
# Timings are never checked here; the bench workflow checks them (tests/benchmarks).
if(NOT TARGET paper_comparison)
  message(STATUS "quadctl: examples not built (QUADCTL_BUILD_EXAMPLES=OFF); figures.demo_blocks skipped")
  return()
endif()
include("${PROJECT_SOURCE_DIR}/cmake/figures/QuadctlFigures.cmake")
quadctl_figures_toolchain(quadctl_toolchain)

set(quadctl_figures_out "${CMAKE_CURRENT_BINARY_DIR}/demo")
add_test(
  NAME figures.demo_blocks
  COMMAND
    ${CMAKE_COMMAND} -DCOMPARISON=$<TARGET_FILE:paper_comparison>
    -DOUTPUT_DIR=${quadctl_figures_out} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    "-DTOOLCHAIN=${quadctl_toolchain}" -DDOCUMENT=${PROJECT_SOURCE_DIR}/README.md -P
    ${CMAKE_CURRENT_SOURCE_DIR}/check_demo_blocks.cmake)
set_tests_properties(figures.demo_blocks PROPERTIES LABELS figures TIMEOUT 300)
