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

# `cmake --build --preset bench` (target run_benchmarks): the suite with the median of five
# repetitions on the console and in <build>/benchmarks.json, then the cost-against-work runs.
set(QUADCTL_BENCHMARK_JSON "${CMAKE_BINARY_DIR}/benchmarks.json")
add_custom_target(
  run_benchmarks
  COMMAND bench_quadctl --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
          --benchmark_format=console --benchmark_out_format=json
          "--benchmark_out=${QUADCTL_BENCHMARK_JSON}"
  COMMAND ${CMAKE_COMMAND} -E echo "Google Benchmark JSON: ${QUADCTL_BENCHMARK_JSON}"
  COMMAND long_run 20 180
  COMMAND long_run 3600 5
  DEPENDS bench_quadctl long_run
  WORKING_DIRECTORY "${CMAKE_BINARY_DIR}"
  USES_TERMINAL
  VERBATIM)
