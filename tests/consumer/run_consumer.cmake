# Driver of the consumer tests (see CMakeLists.txt). Usage:
#   cmake -DMODE=find_package|add_subdirectory -DQUADCTL_SOURCE_DIR=... -DQUADCTL_VERSION=...
#         -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... [-DGENERATOR_PLATFORM=...]
#         [-DGENERATOR_TOOLSET=...] [-DMAKE_PROGRAM=...] [-DCXX_COMPILER=...]
#         [-DBUILD_TYPE=...] [-DEXE_SUFFIX=...] -P run_consumer.cmake
# Fails (non-zero exit, message on stderr) at the first step that does not succeed.
cmake_minimum_required(VERSION 3.25)

foreach(var IN ITEMS MODE QUADCTL_SOURCE_DIR QUADCTL_VERSION CONSUMER_SOURCE_DIR WORK_DIR GENERATOR)
  if("${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT MODE MATCHES "^(find_package|add_subdirectory)$")
  message(FATAL_ERROR "run_consumer.cmake: unknown MODE '${MODE}'")
endif()
if("${BUILD_TYPE}" STREQUAL "")
  set(BUILD_TYPE Release)
endif()

# Arguments every nested configure gets: same generator, compiler and build type.
set(common_args -G "${GENERATOR}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
if(NOT "${GENERATOR_PLATFORM}" STREQUAL "")
  list(APPEND common_args -A "${GENERATOR_PLATFORM}")
endif()
if(NOT "${GENERATOR_TOOLSET}" STREQUAL "")
  list(APPEND common_args -T "${GENERATOR_TOOLSET}")
endif()
if(NOT "${MAKE_PROGRAM}" STREQUAL "")
  list(APPEND common_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(NOT "${CXX_COMPILER}" STREQUAL "")
  list(APPEND common_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()

function(run_step name)
  message(STATUS "[consumer.${MODE}] ${name}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[consumer.${MODE}] ${name} failed (${rc}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(app_build "${WORK_DIR}/app-build")
set(app_args)

if(MODE STREQUAL "find_package")
  set(lib_build "${WORK_DIR}/quadctl-build")
  set(prefix "${WORK_DIR}/prefix")
  run_step("configure quadctl" "${CMAKE_COMMAND}" -S "${QUADCTL_SOURCE_DIR}" -B "${lib_build}"
           ${common_args} -DQUADCTL_BUILD_TESTS=OFF -DQUADCTL_BUILD_EXAMPLES=OFF
           -DQUADCTL_BUILD_BENCHMARKS=OFF -DQUADCTL_INSTALL=ON "-DCMAKE_INSTALL_PREFIX=${prefix}")
  run_step("build quadctl" "${CMAKE_COMMAND}" --build "${lib_build}" --config "${BUILD_TYPE}")
  run_step("install quadctl" "${CMAKE_COMMAND}" --install "${lib_build}" --config "${BUILD_TYPE}")

  # The installed files.
  file(GLOB_RECURSE config_files "${prefix}/*/quadctlConfig.cmake")
  file(GLOB_RECURSE version_files "${prefix}/*/quadctlConfigVersion.cmake")
  file(GLOB_RECURSE target_files "${prefix}/*/quadctlTargets.cmake")
  foreach(kind IN ITEMS config_files version_files target_files)
    list(LENGTH ${kind} n)
    if(NOT n EQUAL 1)
      message(FATAL_ERROR "[consumer.${MODE}] expected one installed ${kind}, found ${n}: ${${kind}}")
    endif()
  endforeach()
  if(NOT EXISTS "${prefix}/include/quadctl/quadctl.hpp")
    message(FATAL_ERROR "[consumer.${MODE}] include/quadctl/quadctl.hpp not installed")
  endif()

  # ARCH_INDEPENDENT: a header-only package must be usable from a project with another
  # pointer size. Evaluate the version file the way find_package does, as a 16-bit project.
  function(check_version requested expect_compatible)
    set(PACKAGE_FIND_NAME quadctl)
    set(PACKAGE_FIND_VERSION "${requested}")
    string(REPLACE "." ";" parts "${requested}")
    list(GET parts 0 PACKAGE_FIND_VERSION_MAJOR)
    list(GET parts 1 PACKAGE_FIND_VERSION_MINOR)
    set(PACKAGE_FIND_VERSION_PATCH 0)
    set(PACKAGE_FIND_VERSION_COUNT 2)
    set(CMAKE_SIZEOF_VOID_P 2)
    include("${version_files}")
    if(PACKAGE_VERSION_UNSUITABLE)
      message(FATAL_ERROR "[consumer.${MODE}] version file rejects a 16-bit consumer: it was "
                          "not written with ARCH_INDEPENDENT")
    endif()
    if(NOT PACKAGE_VERSION STREQUAL QUADCTL_VERSION)
      message(FATAL_ERROR "[consumer.${MODE}] installed version '${PACKAGE_VERSION}', "
                          "project version '${QUADCTL_VERSION}'")
    endif()
    if(expect_compatible AND NOT PACKAGE_VERSION_COMPATIBLE)
      message(FATAL_ERROR "[consumer.${MODE}] version ${requested} should be compatible")
    elseif(NOT expect_compatible AND PACKAGE_VERSION_COMPATIBLE)
      message(FATAL_ERROR "[consumer.${MODE}] version ${requested} should not be compatible")
    endif()
  endfunction()
  string(REPLACE "." ";" own "${QUADCTL_VERSION}")
  list(GET own 0 own_major)
  list(GET own 1 own_minor)
  check_version("${own_major}.${own_minor}" TRUE)
  math(EXPR next_major "${own_major} + 1")
  check_version("${next_major}.0" FALSE)  # SameMajorVersion: the check is live

  run_step("configure consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${app_build}"
           ${common_args} "-DCMAKE_PREFIX_PATH=${prefix}" "-DQUADCTL_EXPECTED_PREFIX=${prefix}"
           "-DQUADCTL_EXPECTED_VERSION=${QUADCTL_VERSION}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
else()
  run_step("configure consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${app_build}"
           ${common_args} "-DQUADCTL_SOURCE_DIR=${QUADCTL_SOURCE_DIR}")
endif()

run_step("build consumer" "${CMAKE_COMMAND}" --build "${app_build}" --config "${BUILD_TYPE}")
set(app "${app_build}/consumer_app${EXE_SUFFIX}")
if(NOT EXISTS "${app}")
  set(app "${app_build}/${BUILD_TYPE}/consumer_app${EXE_SUFFIX}")  # multi-config generators
endif()
if(NOT EXISTS "${app}")
  message(FATAL_ERROR "[consumer.${MODE}] built program not found in ${app_build}")
endif()
run_step("run consumer" "${app}")
if(NOT step_output MATCHES "quadctl consumer OK")
  message(FATAL_ERROR "[consumer.${MODE}] unexpected output:\n${step_output}")
endif()
message(STATUS "[consumer.${MODE}] ${step_output}")
