if(NOT benchmark_FOUND)
  message(STATUS "quadctl: Google Benchmark not found (Debian: libbenchmark-dev); benchmarks skipped")
  # Keep the bench preset's target, so that it fails with a reason instead of "no such target".
  add_custom_target(
    run_benchmarks
    COMMAND ${CMAKE_COMMAND} -E echo
            "run_benchmarks: Google Benchmark not found (Debian: libbenchmark-dev)"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
  return()
endif()

find_package(Threads REQUIRED)

# The suite: models, RK4, controllers, rotor map, whole runs, a threaded batch of runs.
add_executable(bench_quadctl bench_quadctl.cpp)
target_link_libraries(bench_quadctl PRIVATE quadctl::quadctl quadctl_warnings
                                            benchmark::benchmark Threads::Threads)

# Cost against work: `long_run DURATION_S [REPEATS]` (circle2160 motion for any duration).
add_executable(long_run long_run.cpp)
target_link_libraries(long_run PRIVATE quadctl::quadctl quadctl_warnings)

include("${PROJECT_SOURCE_DIR}/cmake/figures/QuadctlFigures.cmake")
quadctl_figures_toolchain(quadctl_bench_toolchain)

# `cmake --build --preset bench` (target run_benchmarks): the suite with the median of five
# repetitions on the console and in <build>/benchmarks.json; the cost-against-work runs (their
# output kept in <build>/long_run_*.txt); the figure blocks readme-bench-table.md,
# readme-bench-long-run.md and readme-bench-targets.md written from them into <build>; and the
# check of the fresh times against tests/benchmarks/RESULTS.md (ratio bands, with a verdict).
set(QUADCTL_BENCHMARK_JSON "${CMAKE_BINARY_DIR}/benchmarks.json")
# Instructions per controller step: bench_quadctl --count-instructions under callgrind (valgrind,
# Debian package valgrind); the fragment readme-bench-instructions.md. Without valgrind the step
# says so and the block is left as it is.
find_program(QUADCTL_VALGRIND valgrind)
set(quadctl_callgrind_dumps "${CMAKE_BINARY_DIR}/callgrind/steps.out")
if(QUADCTL_VALGRIND)
  set(quadctl_count_instructions
      COMMAND ${CMAKE_COMMAND} -E rm -rf "${CMAKE_BINARY_DIR}/callgrind"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_BINARY_DIR}/callgrind"
      COMMAND ${QUADCTL_VALGRIND} --quiet --tool=callgrind --collect-atstart=no
              "--callgrind-out-file=${quadctl_callgrind_dumps}" $<TARGET_FILE:bench_quadctl>
              --count-instructions
      COMMAND ${CMAKE_COMMAND} -DDUMPS=${quadctl_callgrind_dumps} -DSTEPS=2000
              -DOUT_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
              "-DTOOLCHAIN=${quadctl_bench_toolchain}" -P
              ${CMAKE_CURRENT_SOURCE_DIR}/instruction_counts.cmake)
else()
  set(quadctl_count_instructions
      COMMAND ${CMAKE_COMMAND} -E echo
              "run_benchmarks: valgrind not found (Debian: valgrind); instruction counts skipped")
endif()
set(quadctl_long_runs "${CMAKE_BINARY_DIR}/long_run_20_180.txt|${CMAKE_BINARY_DIR}/long_run_3600_5.txt")
add_custom_target(
  run_benchmarks
  COMMAND bench_quadctl --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
          --benchmark_format=console --benchmark_out_format=json
          "--benchmark_out=${QUADCTL_BENCHMARK_JSON}"
  COMMAND ${CMAKE_COMMAND} -E echo "Google Benchmark JSON: ${QUADCTL_BENCHMARK_JSON}"
  ${quadctl_count_instructions}
  COMMAND ${CMAKE_COMMAND} -DLONG_RUN=$<TARGET_FILE:long_run> -DDURATION=20 -DREPEATS=180
          -DOUT=${CMAKE_BINARY_DIR}/long_run_20_180.txt -P
          ${CMAKE_CURRENT_SOURCE_DIR}/run_long_run.cmake
  COMMAND ${CMAKE_COMMAND} -DLONG_RUN=$<TARGET_FILE:long_run> -DDURATION=3600 -DREPEATS=5
          -DOUT=${CMAKE_BINARY_DIR}/long_run_3600_5.txt -P
          ${CMAKE_CURRENT_SOURCE_DIR}/run_long_run.cmake
  COMMAND ${CMAKE_COMMAND} -DJSON=${QUADCTL_BENCHMARK_JSON} -DLONG_RUNS=${quadctl_long_runs}
          -DOUT_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          "-DTOOLCHAIN=${quadctl_bench_toolchain}" -P
          ${CMAKE_CURRENT_SOURCE_DIR}/bench_fragments.cmake
  COMMAND ${CMAKE_COMMAND} -DCOMMITTED=${CMAKE_CURRENT_SOURCE_DIR}/RESULTS.md
          -DFRESH_DIR=${CMAKE_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_figures.cmake
  DEPENDS bench_quadctl long_run
  WORKING_DIRECTORY "${CMAKE_BINARY_DIR}"
  USES_TERMINAL
  VERBATIM)

# `cmake --build build/bench --target update_readme_figures`: writes the fragments of the last
# run_benchmarks into the blocks of README.md (bench-targets) and RESULTS.md (all three). It
# does not run the suite again. (With the examples, the same target also refreshes the demo
# blocks; see examples/CMakeLists.txt.)
set(quadctl_bench_fragments
    "${CMAKE_BINARY_DIR}/readme-bench-table.md|${CMAKE_BINARY_DIR}/readme-bench-long-run.md|${CMAKE_BINARY_DIR}/readme-bench-targets.md"
)
add_custom_target(
  update_readme_figures_bench
  COMMAND
    ${CMAKE_COMMAND}
    "-DDOCUMENTS=${PROJECT_SOURCE_DIR}/README.md|${CMAKE_CURRENT_SOURCE_DIR}/RESULTS.md"
    -DFRAGMENTS=${quadctl_bench_fragments}
    -DOPTIONAL_FRAGMENTS=${CMAKE_BINARY_DIR}/readme-bench-instructions.md
    "-DHINT=Run `cmake --workflow --preset bench` first." -P
    ${PROJECT_SOURCE_DIR}/cmake/figures/update_blocks.cmake
  USES_TERMINAL VERBATIM
  COMMENT "Rewriting the benchmark figure blocks from the last run_benchmarks")
if(TARGET update_readme_figures_demo)
  # Both rewrite README.md: one after the other, never in parallel.
  add_dependencies(update_readme_figures_bench update_readme_figures_demo)
endif()
if(NOT TARGET update_readme_figures)
  add_custom_target(update_readme_figures)
endif()
add_dependencies(update_readme_figures update_readme_figures_bench)
