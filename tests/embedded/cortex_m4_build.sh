#!/bin/sh
# Cross-compiles a float StateTransformationController + rotor map for a Cortex-M4F, links a
# bare-metal image and checks it:
#   1. no double-precision soft-float helper (__aeabi_d*, or any conversion to double) is
#      referenced: the float instantiation must not use double anywhere;
#   2. reports the .text size of the image and of the controller's own code (nm), and fails
#      when the controller's code exceeds the budget.
#
#   cortex_m4_build.sh <quadctl_source_dir> <build_dir> <eigen_include_dirs, ':'-separated>
#                      [budget_bytes (default 16384)]
#
# Environment: ARM_CXX (default arm-none-eabi-g++). Exit status: 0 pass, 1 failure,
# 77 skipped (no arm-none-eabi-g++; ctest SKIP_RETURN_CODE).
set -eu

src="$1"
out="$2"
eigen_dirs="$3"
budget="${4:-16384}"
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
for tool in "$nm" "$size"; do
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
exit $status
