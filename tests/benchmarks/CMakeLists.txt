if(NOT benchmark_FOUND)
  message(STATUS "quadctl: Google Benchmark not found (Debian: libbenchmark-dev); benchmarks skipped")
  return()
endif()
