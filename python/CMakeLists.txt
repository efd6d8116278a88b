# The quadctl Python module (QUADCTL_BUILD_PYTHON): built in place as
# <build>/python/quadctl/_quadctl*.so next to a copy of the package's Python files, so that
# PYTHONPATH=<build>/python imports it; the pytest suite runs against it (ctest -L python).
# `pip install .` at the top builds the same sources with setuptools instead (setup.py).

# The interpreter: the one given (-DPython3_EXECUTABLE=...), else the first of `python3` on the
# PATH and /usr/bin/python3 that has numpy and pytest (the tests run with it; a pyenv or conda
# python3 first on the PATH often has neither).
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(quadctl_path_python3 NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS ${quadctl_path_python3} /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy, pytest"
                      RESULT_VARIABLE quadctl_probe OUTPUT_QUIET ERROR_QUIET)
      if(quadctl_probe EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter of the quadctl module")
        break()
      endif()
    endif()
  endforeach()
endif()

find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_Interpreter_FOUND OR NOT Python3_Development.Module_FOUND)
  message(FATAL_ERROR
    "QUADCTL_BUILD_PYTHON=ON needs Python 3 with its development headers (Python.h); not found"
    " (interpreter: '${Python3_EXECUTABLE}'). Debian/Ubuntu: apt-get install python3-dev"
    " python3-numpy python3-pytest; or point -DPython3_EXECUTABLE=... at another interpreter;"
    " or configure with -DQUADCTL_BUILD_PYTHON=OFF.")
endif()
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR
    "QUADCTL_BUILD_PYTHON=ON needs pybind11's CMake package (pybind11Config.cmake); not found."
    " Debian/Ubuntu: apt-get install pybind11-dev; or pass -Dpybind11_DIR=<dir of"
    " pybind11Config.cmake>; or configure with -DQUADCTL_BUILD_PYTHON=OFF.")
endif()
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy, pytest"
                RESULT_VARIABLE quadctl_probe OUTPUT_QUIET ERROR_VARIABLE quadctl_probe_error)
if(NOT quadctl_probe EQUAL 0)
  message(FATAL_ERROR
    "QUADCTL_BUILD_PYTHON=ON: ${Python3_EXECUTABLE} cannot import numpy and pytest (the module"
    " needs numpy, its tests pytest): ${quadctl_probe_error}Debian/Ubuntu: apt-get install"
    " python3-numpy python3-pytest; or point -DPython3_EXECUTABLE=... at an interpreter that has"
    " them.")
endif()
message(STATUS "quadctl: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}),"
               " pybind11 ${pybind11_VERSION}")

set(QUADCTL_PYTHON_DIR "${CMAKE_CURRENT_BINARY_DIR}")
set(quadctl_package_dir "${QUADCTL_PYTHON_DIR}/quadctl")

# A few translation units, to bound the compiler's memory (about 3.6 GB for the largest,
# bind_types.cpp, with GCC -O2 -g).
pybind11_add_module(
  quadctl_python MODULE NO_EXTRAS src/module.cpp src/bind_core.cpp src/bind_types.cpp
  src/bind_control.cpp src/bind_simulate.cpp)
target_link_libraries(quadctl_python PRIVATE quadctl::quadctl)
# pybind11's headers do not pass the project's strict set (quadctl_warnings); this code passes
# -Wall -Wextra.
target_compile_options(quadctl_python PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
set_target_properties(quadctl_python PROPERTIES OUTPUT_NAME _quadctl LIBRARY_OUTPUT_DIRECTORY
                                                                   "${quadctl_package_dir}")

# The package's Python files next to the module (copied whenever they change).
set(quadctl_package_files __init__.py __init__.pyi py.typed)
set(quadctl_package_outputs "")
foreach(file IN LISTS quadctl_package_files)
  add_custom_command(
    OUTPUT "${quadctl_package_dir}/${file}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/quadctl/${file}"
            "${quadctl_package_dir}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/quadctl/${file}"
    COMMENT "quadctl package: ${file}")
  list(APPEND quadctl_package_outputs "${quadctl_package_dir}/${file}")
endforeach()
add_custom_target(quadctl_python_package ALL DEPENDS ${quadctl_package_outputs})
add_dependencies(quadctl_python quadctl_python_package)

# The C++ side of the equivalence tests: the CLI's own scenario code (examples/common).
add_executable(quadctl_python_reference tests/cpp/reference_run.cpp)
target_link_libraries(quadctl_python_reference PRIVATE quadctl::quadctl)
if(TARGET quadctl_warnings)
  target_link_libraries(quadctl_python_reference PRIVATE quadctl_warnings)
endif()
target_include_directories(quadctl_python_reference PRIVATE "${PROJECT_SOURCE_DIR}/examples")

# pytest, one ctest entry per test file, against the in-place module (label python).
enable_testing()
if(PROJECT_IS_TOP_LEVEL AND NOT QUADCTL_BUILD_TESTS)
  # The top enables testing only with QUADCTL_BUILD_TESTS; without it, `ctest` at the top of the
  # build still finds these tests.
  file(RELATIVE_PATH quadctl_python_rel "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
  file(WRITE "${PROJECT_BINARY_DIR}/CTestTestfile.cmake"
       "# Written by python/CMakeLists.txt (QUADCTL_BUILD_TESTS=OFF)\nsubdirs(\"${quadctl_python_rel}\")\n")
endif()
set(quadctl_python_env
    "PYTHONPATH=${QUADCTL_PYTHON_DIR}" "PYTHONDONTWRITEBYTECODE=1"
    "QUADCTL_REFERENCE_RUN=$<TARGET_FILE:quadctl_python_reference>"
    "MPLBACKEND=Agg")
if(TARGET circle_tracking)
  list(APPEND quadctl_python_env "QUADCTL_CIRCLE_TRACKING=$<TARGET_FILE:circle_tracking>")
endif()
if(TARGET monte_carlo)
  list(APPEND quadctl_python_env "QUADCTL_MONTE_CARLO=$<TARGET_FILE:monte_carlo>")
endif()
file(GLOB quadctl_python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
foreach(test_file IN LISTS quadctl_python_tests)
  get_filename_component(test_name "${test_file}" NAME_WE)
  add_test(NAME python.${test_name}
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${test_file}"
           WORKING_DIRECTORY "${QUADCTL_PYTHON_DIR}")
  set_tests_properties(python.${test_name} PROPERTIES LABELS python ENVIRONMENT
                                                      "${quadctl_python_env}")
endforeach()
