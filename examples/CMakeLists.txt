# Examples: closed-loop runs linking the headers.
add_executable(circle_tracking circle_tracking.cpp)
target_link_libraries(circle_tracking PRIVATE quadctl::quadctl quadctl_warnings)
target_include_directories(circle_tracking PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

# The demo; its Monte Carlo campaign (common/monte_carlo_demo.hpp) needs nlohmann_json and threads.
add_executable(paper_comparison paper_comparison.cpp)
target_link_libraries(paper_comparison PRIVATE quadctl::quadctl quadctl_warnings
                                               nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(paper_comparison PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

# Monte Carlo campaigns (docs/monte-carlo.md): CLI11 and nlohmann_json (cmake/QuadctlDependencies.cmake).
add_executable(monte_carlo monte_carlo.cpp)
target_link_libraries(monte_carlo PRIVATE quadctl::quadctl quadctl_warnings CLI11::CLI11
                                          nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(monte_carlo PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(closed_loop_example closed_loop_example.cpp)
target_link_libraries(closed_loop_example PRIVATE quadctl::quadctl quadctl_warnings)

add_executable(one_step_example one_step_example.cpp)
target_link_libraries(one_step_example PRIVATE quadctl::quadctl quadctl_warnings)

include("${PROJECT_SOURCE_DIR}/cmake/figures/QuadctlFigures.cmake")
quadctl_figures_toolchain(QUADCTL_FIGURES_TOOLCHAIN)
set(QUADCTL_FIGURES_DIR "${PROJECT_SOURCE_DIR}/cmake/figures")

# The demo: every run of the comparison, the report, the figures (gnuplot, when present) and
# the README's figure blocks, all under <build>/results; nothing outside the build folder.
set(QUADCTL_DEMO_DIR "${PROJECT_BINARY_DIR}/results")
add_custom_target(
  demo
  COMMAND
    ${CMAKE_COMMAND} -DCOMPARISON=$<TARGET_FILE:paper_comparison> -DOUTPUT_DIR=${QUADCTL_DEMO_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DTOOLCHAIN=${QUADCTL_FIGURES_TOOLCHAIN}" -P
    ${CMAKE_CURRENT_SOURCE_DIR}/run_demo.cmake
  DEPENDS paper_comparison circle_tracking
  USES_TERMINAL VERBATIM
  COMMENT "Running the circle-tracking comparison into ${QUADCTL_DEMO_DIR}")

# `cmake --build <build> --target update_docs_figures`: runs the demo, then copies its PNG
# figures into the tracked docs/ (only those that changed).
add_custom_target(
  update_docs_figures
  COMMAND ${CMAKE_COMMAND} -DFROM=${QUADCTL_DEMO_DIR} -DTO=${PROJECT_SOURCE_DIR}/docs -P
          ${QUADCTL_FIGURES_DIR}/copy_figures.cmake
  USES_TERMINAL VERBATIM
  COMMENT "Copying the demo's figures into ${PROJECT_SOURCE_DIR}/docs")
add_dependencies(update_docs_figures demo)

# `cmake --build <build> --target update_readme_figures`: runs the demo and the Cortex-M4F check
# (when arm-none-eabi-g++ is there), then rewrites the README's blocks demo-table, demo-claims,
# demo-studies, demo-robustness, demo-campaign and embedded-sizes from their fresh fragments.
# The bench build adds the benchmark blocks to the same target (tests/benchmarks).
find_program(QUADCTL_ARM_CXX arm-none-eabi-g++ DOC "arm-none-eabi-g++ for the Cortex-M4F check")
if(QUADCTL_ARM_CXX)
  set(quadctl_arm_cxx "${QUADCTL_ARM_CXX}")
else()
  set(quadctl_arm_cxx arm-none-eabi-g++)
endif()
set(QUADCTL_EMBEDDED_TEXT_BUDGET 16384 CACHE STRING
    "Largest controller code size [bytes] the Cortex-M4F check accepts")
set(quadctl_embedded_dir "${PROJECT_BINARY_DIR}/embedded/cortex_m4")
set(quadctl_demo_fragments
    "${QUADCTL_DEMO_DIR}/readme-demo-table.md|${QUADCTL_DEMO_DIR}/readme-demo-claims.md|${QUADCTL_DEMO_DIR}/readme-demo-studies.md|${QUADCTL_DEMO_DIR}/readme-demo-robustness.md|${QUADCTL_DEMO_DIR}/readme-demo-campaign.md"
)
add_custom_target(
  update_readme_figures_demo
  COMMAND
    ${CMAKE_COMMAND} -E env ARM_CXX=${quadctl_arm_cxx} ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT_DIR=${quadctl_embedded_dir}
    "-DEIGEN_DIRS=$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,:>"
    -DBUDGET=${QUADCTL_EMBEDDED_TEXT_BUDGET}
    "-DBY=the Cortex-M4F check (`update_readme_figures`)" -P
    ${PROJECT_SOURCE_DIR}/tests/embedded/cortex_m4_check.cmake
  COMMAND
    ${CMAKE_COMMAND} "-DDOCUMENTS=${PROJECT_SOURCE_DIR}/README.md|${PROJECT_SOURCE_DIR}/docs/c-api.md"
    -DFRAGMENTS=${quadctl_demo_fragments}
    "-DOPTIONAL_FRAGMENTS=${quadctl_embedded_dir}/readme-embedded-sizes.md|${quadctl_embedded_dir}/readme-embedded-c-api-sizes.md"
    -P
    ${QUADCTL_FIGURES_DIR}/update_blocks.cmake
  USES_TERMINAL VERBATIM
  COMMENT "Rewriting the README's demo and Cortex-M4F figure blocks")
add_dependencies(update_readme_figures_demo demo)
if(NOT TARGET update_readme_figures)
  add_custom_target(update_readme_figures)
endif()
add_dependencies(update_readme_figures update_readme_figures_demo)
