#!/bin/sh
# Cross-compiles a float StateTransformationController + rotor map for a Cortex-M4F, links a
# bare-metal image and checks it:
#   1. no double-precision soft-float helper (__aeabi_d*, or any conversion to double) is
#      referenced: the float instantiation must not use double anywhere;
#   2. reports the .text size of the image and of the controller's own code (nm), and fails
#      when the controller's code exceeds the budget.
# Then the same for the C API (docs/c-api.md): src/quadctl_c.cpp (arm-none-eabi-g++) with the
# firmware example examples/firmware and tests/embedded/c_api_firmware.c (arm-none-eabi-gcc,
# C99), linked twice: with every controller kind, and with the state transformation alone
# (-DQUADCTL_C_ENABLE_*=0, what the example flies), by the C driver (no C++ runtime). Each image
# must reference no double helper,
# no heap (malloc/free/sbrk, operator new/delete) and no exception or RTTI machinery; its C API
# code must stay within the second budget.
#
#   cortex_m4_build.sh <quadctl_source_dir> <build_dir> <eigen_include_dirs, ':'-separated>
#                      [budget_bytes (default 16384)] [c_api_budget_bytes (default 49152)]
#
# Environment: ARM_CXX (default arm-none-eabi-g++; arm-none-eabi-gcc is taken from beside it).
# Exit status: 0 pass, 1 failure, 77 skipped (no arm-none-eabi-g++; ctest SKIP_RETURN_CODE).
set -eu

src="$1"
out="$2"
eigen_dirs="$3"
budget="${4:-16384}"
c_api_budget="${5:-49152}"
here="$(cd "$(dirname "$0")" && pwd)"

cxx="${ARM_CXX:-arm-none-eabi-g++}"
if ! command -v "$cxx" >/dev/null 2>&1; then
  echo "SKIP: $cxx not found (Debian: gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib);" \
       "the Cortex-M4F build was not checked"
  exit 77
fi
prefix="${cxx%g++}"
nm="${prefix}nm"
size="${prefix}size"
cc="${prefix}gcc"
for tool in "$nm" "$size" "$cc"; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not found next to $cxx"
    exit 77
  fi
done

includes="-I$src/include"
old_ifs="$IFS"
IFS=':'
for d in $eigen_dirs; do
  [ -n "$d" ] && includes="$includes -isystem $d"
done
IFS="$old_ifs"

mkdir -p "$out"
cpu="-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
cxxflags="$cpu -Os -std=c++17 -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections
  -Wall -Wextra -Wdouble-promotion -Werror"
ldflags="$cpu --specs=nano.specs --specs=nosys.specs -nostartfiles -Wl,--gc-sections
  -T$here/cortex_m4.ld -Wl,-Map=$out/firmware.map"

echo "== $("$cxx" --version | head -n 1)"
echo "== compile: $cxx $cxxflags" | tr '\n' ' '
echo
# shellcheck disable=SC2086
"$cxx" $cxxflags $includes -c "$here/firmware.cpp" -o "$out/firmware.o"
# shellcheck disable=SC2086
"$cxx" $ldflags "$out/firmware.o" -o "$out/firmware.elf"

status=0

# 1. No double precision: no helper of the double soft-float ABI, in the object or the image.
double_helpers='__aeabi_d[a-z0-9_]*|__aeabi_[a-z0-9]*2d|__(add|sub|mul|div|neg)df3|__extendsfdf2|__truncdfsf2|__(eq|ne|lt|le|gt|ge|un)df2|__fix[a-z]*df[a-z]*|__float[a-z]*df'
found="$("$nm" "$out/firmware.o" "$out/firmware.elf" | grep -E " ($double_helpers)\$" || true)"
if [ -n "$found" ]; then
  echo "FAIL: double-precision soft-float helpers referenced (a double in the float build):"
  echo "$found"
  status=1
else
  echo "ok: no double-precision soft-float helper (__aeabi_d*, *2d, *df*) referenced"
fi

# 2. Sizes. Aliased symbols (C1/C2 constructors) share an address: count each address once.
echo "== section sizes (${size##*/} -A)"
"$size" -A "$out/firmware.elf" | grep -E '^(section|\.isr_vector|\.text|\.data|\.bss|\.ARM)' || true
text_total="$("$size" -A "$out/firmware.elf" | awk '$1 == ".text" { print $2 }')"
"$nm" -S --size-sort -C -t d "$out/firmware.elf" |
  awk '$3 ~ /^[tTwW]$/ && !seen[$1]++ { $1 = ""; print }' > "$out/text_symbols.txt"
# Our translation unit's code is C++ (a '::' in the name: quadctl, Eigen and std templates,
# the firmware's helpers) or the firmware's extern "C" entry points; libm and libc are C.
own='::|^ *[0-9]+ [tTwW] (quadctl_fw_|firmware_main)'
echo "== the controller's own code: quadctl, Eigen, std templates, firmware loop (nm --size-sort, bytes)"
grep -E "$own" "$out/text_symbols.txt" | cut -c1-160
controller_bytes="$(grep -E "$own" "$out/text_symbols.txt" | awk '{ s += $1 } END { print s + 0 }')"
step_bytes="$(grep -E 'quadctl::CascadeController' "$out/text_symbols.txt" |
  awk '{ s += $1 } END { print s + 0 }')"
echo "== library code in the image (libm, libc) and startup"
grep -vE "$own" "$out/text_symbols.txt" | cut -c1-160
library_bytes="$(grep -vE "$own" "$out/text_symbols.txt" | awk '{ s += $1 } END { print s + 0 }')"
echo "SUMMARY: image .text = ${text_total} bytes; controller code = ${controller_bytes} bytes" \
     "(of which CascadeController members ${step_bytes}); library + startup = ${library_bytes} bytes;" \
     "budget for the controller code ${budget} bytes"
if [ "$controller_bytes" -gt "$budget" ]; then
  echo "FAIL: the controller code exceeds the budget"
  status=1
fi

# ---------------------------------------------------------------------------------------
# 3. The C API with the firmware example.
fw="$src/examples/firmware"
c_api_cxxflags="$cxxflags -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast"
cflags="$cpu -Os -std=c99 -ffunction-sections -fdata-sections -Wall -Wextra -Wpedantic
  -Wconversion -Wdouble-promotion -Werror"
echo "== C API: compile (C++): $cxx $c_api_cxxflags" | tr '\n' ' '
echo
echo "== C API: compile (C):   $cc $cflags" | tr '\n' ' '
echo
# shellcheck disable=SC2086
"$cc" $cflags -I"$fw" -I"$src/include" -c "$fw/firmware_controller.c" -o "$out/firmware_controller.o"
# shellcheck disable=SC2086
"$cc" $cflags -I"$fw" -I"$src/include" -c "$here/c_api_firmware.c" -o "$out/c_api_firmware.o"
"$nm" --defined-only "$out/firmware_controller.o" | awk '{ print $NF }' > "$out/firmware_names.txt"
"$nm" --defined-only "$out/c_api_firmware.o" | awk '{ print $NF }' > "$out/harness_names.txt"

heap_symbols='malloc|free|calloc|realloc|_malloc_r|_free_r|_calloc_r|_realloc_r|_sbrk|_sbrk_r|_Znw[jm].*|_Zna[jm].*|_ZdlPv.*|_ZdaPv.*'
exception_symbols='__cxa_[a-z_]*|__gxx_personality_[a-z0-9]*|_Unwind_[A-Za-z_]*|__aeabi_unwind_cpp_pr[0-9]|_ZTI.*|_ZTS.*'

# c_api_image <name> <extra C++ flags...>: compile src/quadctl_c.cpp, link, check, print SUMMARY.
c_api_image() {
  name="$1"
  shift
  echo "== C API image $name: src/quadctl_c.cpp $*"
  # shellcheck disable=SC2086
  "$cxx" $c_api_cxxflags "$@" $includes -c "$src/src/quadctl_c.cpp" -o "$out/$name-quadctl_c.o"
  # Linked by the C driver, as a C firmware links: the C++ file needs no C++ runtime.
  # shellcheck disable=SC2086
  "$cc" $cpu --specs=nano.specs --specs=nosys.specs -nostartfiles -Wl,--gc-sections \
    "-T$here/cortex_m4.ld" "-Wl,-Map=$out/$name.map" "$out/c_api_firmware.o" \
    "$out/firmware_controller.o" "$out/$name-quadctl_c.o" -lm -o "$out/$name.elf"
  objects="$out/c_api_firmware.o $out/firmware_controller.o $out/$name-quadctl_c.o"
  # shellcheck disable=SC2086
  found="$("$nm" $objects "$out/$name.elf" | grep -E " ($double_helpers)\$" || true)"
  if [ -n "$found" ]; then
    echo "FAIL: $name: double-precision soft-float helpers referenced:"
    echo "$found"
    status=1
  else
    echo "ok: $name: no double-precision soft-float helper (__aeabi_d*, *2d, *df*) referenced"
  fi
  # shellcheck disable=SC2086
  found="$("$nm" $objects "$out/$name.elf" | grep -E " ($heap_symbols)\$" || true)"
  if [ -n "$found" ]; then
    echo "FAIL: $name: heap functions referenced (malloc/free/sbrk, operator new/delete):"
    echo "$found"
    status=1
  else
    echo "ok: $name: no heap (malloc, free, sbrk, operator new, operator delete) referenced"
  fi
  # shellcheck disable=SC2086
  found="$("$nm" $objects "$out/$name.elf" | grep -E " ($exception_symbols)\$" || true)"
  if [ -n "$found" ]; then
    echo "FAIL: $name: exception or RTTI machinery referenced:"
    echo "$found"
    status=1
  else
    echo "ok: $name: no exception or RTTI machinery (__cxa_*, personality, _Unwind_*, typeinfo)"
  fi

  "$size" -A "$out/$name.elf" | grep -E '^(section|\.isr_vector|\.text|\.data|\.bss)' || true
  image_text="$("$size" -A "$out/$name.elf" | awk '$1 == ".text" { print $2 }')"
  ram="$("$size" -A "$out/$name.elf" | awk '$1 == ".bss" || $1 == ".data" { s += $2 } END { print s + 0 }')"
  # size, type, name of each function (mangled), each address once; then by object.
  "$nm" -S --size-sort -t d "$out/$name.elf" |
    awk '$3 ~ /^[tTwW]$/ && !seen[$1]++ { print $2 + 0, $4 }' > "$out/$name-symbols.txt"
  "$nm" --defined-only "$out/$name-quadctl_c.o" | awk '{ print $NF }' > "$out/$name-c_api_names.txt"
  sum_of() {  # sum_of <names file>: bytes of the image's functions named in it
    awk 'NR == FNR { want[$1] = 1; next } ($2 in want) { s += $1 } END { print s + 0 }' "$1" \
      "$out/$name-symbols.txt"
  }
  c_api_bytes="$(sum_of "$out/$name-c_api_names.txt")"
  firmware_bytes="$(sum_of "$out/firmware_names.txt")"
  harness_bytes="$(sum_of "$out/harness_names.txt")"
  total_bytes="$(awk '{ s += $1 } END { print s + 0 }' "$out/$name-symbols.txt")"
  library_bytes=$((total_bytes - c_api_bytes - firmware_bytes - harness_bytes))
  echo "== $name: the C API's code (src/quadctl_c.cpp: quadctl, Eigen; bytes, largest last)"
  awk 'NR == FNR { want[$1] = 1; next } ($2 in want)' "$out/$name-c_api_names.txt" \
    "$out/$name-symbols.txt" | tail -n 12 | cut -c1-160
  echo "SUMMARY-C-API $name: image .text = ${image_text} bytes; C API code = ${c_api_bytes} bytes;" \
       "firmware example = ${firmware_bytes} bytes; test loop and startup = ${harness_bytes} bytes;" \
       "library = ${library_bytes} bytes; RAM .data + .bss = ${ram} bytes; budget for the C API" \
       "code ${c_api_budget} bytes"
  if [ "$c_api_bytes" -gt "$c_api_budget" ]; then
    echo "FAIL: $name: the C API code exceeds the budget"
    status=1
  fi
}

c_api_image c_api_firmware
c_api_image c_api_firmware_st -DQUADCTL_C_ENABLE_SAA_PD=0 -DQUADCTL_C_ENABLE_GEOMETRIC=0 \
  -DQUADCTL_C_ENABLE_STATE_TRANSFORMATION_SO3=0
exit $status
