# The monte_carlo example (docs/monte-carlo.md): shards against the unsharded run, threads,
# rerunning one run, bad usage, merge's checks, the percentiles, the demo's campaign on fewer runs
# (DemoCampaign.*: threads, CDF data, block, config file, figures), and the campaign through GNU
# parallel and through a one-node Slurm started by the test. ctest -L monte_carlo.
if(NOT TARGET monte_carlo)
  message(STATUS "quadctl: examples are off; monte_carlo tests skipped")
  return()
endif()

add_executable(quadctl_monte_carlo_tests test_monte_carlo.cpp)
target_link_libraries(quadctl_monte_carlo_tests PRIVATE quadctl::quadctl quadctl_warnings
                      nlohmann_json::nlohmann_json Threads::Threads GTest::gtest_main)
target_include_directories(quadctl_monte_carlo_tests PRIVATE "${PROJECT_SOURCE_DIR}/examples")
target_compile_definitions(quadctl_monte_carlo_tests
                           PRIVATE QUADCTL_MONTE_CARLO="$<TARGET_FILE:monte_carlo>")
add_dependencies(quadctl_monte_carlo_tests monte_carlo)
gtest_discover_tests(quadctl_monte_carlo_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS monte_carlo TIMEOUT 60)

# Skipped (exit 77) where GNU parallel, or Slurm and MUNGE, are not installed.
find_program(QUADCTL_BASH bash REQUIRED)
add_test(NAME monte_carlo.gnu_parallel
         COMMAND ${QUADCTL_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/parallel_campaign.sh
                 $<TARGET_FILE:monte_carlo> ${CMAKE_CURRENT_BINARY_DIR}/parallel)
add_test(NAME monte_carlo.slurm
         COMMAND ${QUADCTL_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign.sh
                 $<TARGET_FILE:monte_carlo> ${PROJECT_SOURCE_DIR}/scripts/monte_carlo.sbatch
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(monte_carlo.gnu_parallel monte_carlo.slurm
                     PROPERTIES LABELS monte_carlo SKIP_RETURN_CODE 77 TIMEOUT 60)
# The Slurm test starts daemons: never two at once.
set_tests_properties(monte_carlo.slurm PROPERTIES RUN_SERIAL TRUE)
