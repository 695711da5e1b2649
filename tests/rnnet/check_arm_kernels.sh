#!/bin/sh
# Cross-compiles the ARM64 int8 kernels and runs their bit-exactness check under qemu.
# Needs the Debian packages g++-aarch64-linux-gnu and qemu-user-static (not build
# dependencies; only for this check). Usage: tests/rnnet/check_arm_kernels.sh
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${TMPDIR:-/tmp}/rnnet_arm_check
mkdir -p "$out"
cxx=aarch64-linux-gnu-g++
flags="-O2 -std=c++17 -Wall -Wextra -Werror -I$root"
for f in kernel_scalar kernel_neon int8_kernel; do
  $cxx $flags -c "$root/pipeline/rnnet/$f.cpp" -o "$out/$f.o"
done
$cxx $flags -march=armv8.2-a+dotprod -c "$root/pipeline/rnnet/kernel_neon_dot.cpp" -o "$out/kernel_neon_dot.o"
$cxx $flags -c "$root/tests/rnnet/arm_kernel_check.cpp" -o "$out/check.o"
$cxx -static "$out"/*.o -o "$out/arm_kernel_check"
# "-cpu max" reports the dot-product extension (HWCAP_ASIMDDP), so both kernels run.
qemu-aarch64-static -cpu max "$out/arm_kernel_check"
