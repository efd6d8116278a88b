# The format check: every C and C++ source of the repository is as clang-format (.clang-format at
# the top) writes it. Exit 77 (ctest: skipped) with a message when clang-format is missing.
#
#   cmake -DSOURCE_DIR=<repo> [-DCLANG_FORMAT=<clang-format>] -P check_format.cmake
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "check_format.cmake: -DSOURCE_DIR=... is required")
endif()
if(NOT DEFINED CLANG_FORMAT OR NOT CLANG_FORMAT)
  find_program(CLANG_FORMAT NAMES clang-format clang-format-14 clang-format-15 clang-format-16)
endif()
if(NOT CLANG_FORMAT)
  message("format: clang-format not found (Debian: apt-get install clang-format); check skipped")
  cmake_language(EXIT 77)
endif()
set(files "")
foreach(dir include src examples tests)
  file(GLOB_RECURSE found "${SOURCE_DIR}/${dir}/*.hpp" "${SOURCE_DIR}/${dir}/*.cpp"
       "${SOURCE_DIR}/${dir}/*.h" "${SOURCE_DIR}/${dir}/*.c")
  list(APPEND files ${found})
endforeach()
list(FILTER files EXCLUDE REGEX "/tests/fuzz/corpus/")
list(LENGTH files count)
if(count LESS 50)
  message(FATAL_ERROR "format: only ${count} sources found under ${SOURCE_DIR}")
endif()
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror ${files}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "format: some files are not clang-formatted (run clang-format -i on them):\n${err}")
endif()
message(STATUS "format: ${count} files are clang-formatted")
