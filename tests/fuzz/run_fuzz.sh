#!/bin/sh
# Builds the quadctl libFuzzer target with clang++ (no CMake needed) and runs it.
#
#   tests/fuzz/run_fuzz.sh [seconds]      (default 60)
#
# Environment: CXX (default: clang++, else clang++-14), EIGEN_INCLUDE (default: found via
# pkg-config eigen3, else /usr/include/eigen3), FUZZ_BUILD_DIR (default: build/fuzz),
# FUZZ_JOBS (parallel fuzzing processes, default 1).
# Exit status: 0 when the run ended without a crash, non-zero on a crash, a property
# violation (abort), a sanitizer report or a build failure.
set -eu

seconds="${1:-60}"
case "$seconds" in
  '' | *[!0-9]*) echo "run_fuzz.sh: seconds must be a positive integer, got '$seconds'" >&2; exit 2 ;;
esac

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${FUZZ_BUILD_DIR:-$root/build/fuzz}"
jobs="${FUZZ_JOBS:-1}"

if [ -z "${CXX:-}" ]; then
  if command -v clang++ >/dev/null 2>&1; then CXX=clang++
  elif command -v clang++-14 >/dev/null 2>&1; then CXX=clang++-14
  else echo "run_fuzz.sh: clang++ not found (libFuzzer needs clang)" >&2; exit 1
  fi
fi
if [ -z "${EIGEN_INCLUDE:-}" ]; then
  EIGEN_INCLUDE="$(pkg-config --variable=includedir eigen3 2>/dev/null || true)"
  [ -n "$EIGEN_INCLUDE" ] && [ -d "$EIGEN_INCLUDE/eigen3" ] && EIGEN_INCLUDE="$EIGEN_INCLUDE/eigen3"
  [ -f "$EIGEN_INCLUDE/Eigen/Core" ] || EIGEN_INCLUDE=/usr/include/eigen3
fi

mkdir -p "$build/corpus" "$build/artifacts"
# Seed corpus (checked in) is copied, so that the run never writes into the source tree.
if [ -d "$here/corpus" ]; then cp -f "$here/corpus/"* "$build/corpus/" 2>/dev/null || true; fi

echo "run_fuzz.sh: building with $CXX"
"$CXX" -std=c++17 -g -O1 -fno-omit-frame-pointer \
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion -Werror \
  -I"$root/include" -isystem "$EIGEN_INCLUDE" \
  "$here/fuzz_controller.cpp" -o "$build/fuzz_controller"

echo "run_fuzz.sh: fuzzing for ${seconds}s ($jobs job(s))"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
status=0
if [ "$jobs" -gt 1 ]; then
  set -- -fork="$jobs"
else
  set --
fi
"$build/fuzz_controller" "$@" -max_total_time="$seconds" -max_len=512 -timeout=10 \
  -print_final_stats=1 -artifact_prefix="$build/artifacts/" "$build/corpus" || status=$?
echo "run_fuzz.sh: fuzzing finished, exit $status"
exit $status
