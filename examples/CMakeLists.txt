# Examples: closed-loop runs linking the headers.
add_executable(circle_tracking circle_tracking.cpp)
target_link_libraries(circle_tracking PRIVATE quadctl::quadctl quadctl_warnings)
target_include_directories(circle_tracking PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(paper_comparison paper_comparison.cpp)
target_link_libraries(paper_comparison PRIVATE quadctl::quadctl quadctl_warnings)
target_include_directories(paper_comparison PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(closed_loop_example closed_loop_example.cpp)
target_link_libraries(closed_loop_example PRIVATE quadctl::quadctl quadctl_warnings)

# The demo: every run of the comparison, the report, the figures (gnuplot, when present).
set(QUADCTL_DEMO_DIR "${PROJECT_BINARY_DIR}/results")
add_custom_target(
  demo
  COMMAND
    ${CMAKE_COMMAND} -DCOMPARISON=$<TARGET_FILE:paper_comparison> -DOUTPUT_DIR=${QUADCTL_DEMO_DIR}
    -DDOCS_DIR=${PROJECT_SOURCE_DIR}/docs -P ${CMAKE_CURRENT_SOURCE_DIR}/run_demo.cmake
  DEPENDS paper_comparison circle_tracking
  USES_TERMINAL
  COMMENT "Running the circle-tracking comparison into ${QUADCTL_DEMO_DIR}")

add_executable(one_step_example one_step_example.cpp)
target_link_libraries(one_step_example PRIVATE quadctl::quadctl quadctl_warnings)
