# Dependencies: installed packages first (Debian: libeigen3-dev, libgtest-dev), otherwise
# FetchContent downloads them (FIND_PACKAGE_ARGS), so a user with internet needs nothing else.
include(FetchContent)
include(GNUInstallDirs)

FetchContent_Declare(
  Eigen3
  URL https://gitlab.com/libeigen/eigen/-/archive/3.4.0/eigen-3.4.0.tar.gz
  URL_HASH SHA256=8586084f71f9bde545ee7fa6d00288b264a2b7ac3607b974e54d13e7162c1c72
  FIND_PACKAGE_ARGS 3.3 NAMES Eigen3)
# Only consulted when Eigen is fetched: keep its docs and tests out of our build.
set(CMAKE_POLICY_DEFAULT_CMP0077 NEW)
set(EIGEN_BUILD_DOC OFF)
set(EIGEN_BUILD_PKGCONFIG OFF)
set(EIGEN_BUILD_TESTING OFF)
FetchContent_MakeAvailable(Eigen3)
if(NOT TARGET Eigen3::Eigen)
  message(FATAL_ERROR "quadctl: Eigen3::Eigen was neither found nor fetched")
endif()

if(QUADCTL_BUILD_TESTS)
  FetchContent_Declare(
    GTest
    URL https://github.com/google/googletest/archive/refs/tags/release-1.12.1.tar.gz
    URL_HASH SHA256=81964fe578e9bd7c94dfdb09c8e4d6e6759e19967e397dbea48d1c10e45d0df2
    FIND_PACKAGE_ARGS NAMES GTest)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  FetchContent_MakeAvailable(GTest)
endif()

if(QUADCTL_BUILD_BENCHMARKS)
  # Benchmarks are optional: built only where Google Benchmark is installed.
  find_package(benchmark QUIET)
endif()
