#!/bin/sh
# Cross-builds for arm64 and runs the tests under qemu-aarch64-static, the int8 kernels on CPU
# models with and without the dot-product extension. By default only the tests of the
# architecture-specific code (core, RN-Net: what CI runs); --full builds the whole tree and runs
# the whole unit suite under qemu (about 25-40 min on 2 cores); --package also makes the arm64
# .deb and runs the packaged rig on a small room (scripts/arm64-package.sh).
#
# Usage: scripts/arm64-test.sh [--full] [--package] [TARGET...]   (default: core_tests rnnet_tests)
# Environment: RIG_ARM64_SYSROOT (default /work/arm64-sysroot), RIG_ARM64_BUILD (default
# build-arm64 in the repository), RIG_JOBS (default: the number of CPUs).
set -eu

repo=$(cd "$(dirname "$0")/.." && pwd)
sysroot=${RIG_ARM64_SYSROOT:-/work/arm64-sysroot}
build=${RIG_ARM64_BUILD:-$repo/build-arm64}
jobs=${RIG_JOBS:-$(nproc)}
package=0
full=0
while [ $# -gt 0 ]; do
  case "$1" in
    --package) package=1 ;;
    --full) full=1 ;;
    --*) echo "arm64-test: unknown option $1" >&2 && exit 2 ;;
    *) break ;;
  esac
  shift
done
targets=${*:-core_tests rnnet_tests}
[ "$full" = 1 ] && targets=all

sh "$repo/scripts/arm64-sysroot.sh" "$sysroot"

# ccache (when there) makes CI reruns on the same machine cheap; a fresh one compiles everything.
launcher=""
command -v ccache >/dev/null &&
  launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
# shellcheck disable=SC2086
cmake -S "$repo" -B "$build" -G Ninja -DRIG_WERROR=ON $launcher \
  -DCMAKE_TOOLCHAIN_FILE="$repo/cmake/toolchain-aarch64.cmake" -DRIG_ARM64_SYSROOT="$sysroot"
# The package needs every installed program (rigd and rigctl only where the tree has them).
if [ "$package" = 1 ] && [ "$full" = 0 ]; then
  for exe in rig rigd rigctl; do
    ninja -C "$build" -t query "$exe" >/dev/null 2>&1 && targets="$targets $exe"
  done
fi
# shellcheck disable=SC2086
ninja -C "$build" -j "$jobs" $targets

# ctest runs every test that was built through CMAKE_CROSSCOMPILING_EMULATOR (qemu -cpu max);
# tests of targets not built here are only placeholders, so they are left out. Timeouts are
# the native ones scaled for emulation (tests/CMakeLists.txt).
# Without --full only the tests defined in the TARGETs' folders (ctest run in a sub-folder of
# the build runs that folder's tests), so a build folder where the whole tree was built once
# does not run the whole suite in CI.
dirs=$build
if [ "$full" = 0 ]; then
  dirs=$(for target in $targets; do
    find "$build/tests" -name "$target" -type f -perm -u+x -exec dirname {} \;
  done | sort -u)
fi
# RIG_ARM64_EXCLUDE (a ctest -E regex) leaves tests out under emulation, e.g. one that hangs
# and would sit out its whole scaled timeout (docs/arm64.md); none by default.
exclude=${RIG_ARM64_EXCLUDE:-}
[ -n "$exclude" ] && echo "left out under emulation: $exclude"
start=$(date +%s)
for dir in $dirs; do
  (cd "$dir" && ctest -j "$jobs" -L unit --output-on-failure -E "_NOT_BUILT${exclude:+|$exclude}")
done
echo "unit tests under qemu: $(($(date +%s) - start)) s wall"

# The NEON kernels are chosen at run time from HWCAP, so each CPU model exercises a different
# set: cortex-a72 has plain NEON only, cortex-a76 and max also have SDOT. Each must match the
# scalar reference bit for bit (tests/rnnet/kernel_test.cpp), and report the kernels it used.
if [ -x "$build/tests/rnnet/rnnet_tests" ]; then
  for cpu in cortex-a72 cortex-a76 max; do
    echo "== int8 kernels on qemu -cpu $cpu"
    out=$(qemu-aarch64-static -cpu "$cpu" -L "$sysroot" "$build/tests/rnnet/rnnet_tests" \
      --gtest_filter='RnnetKernels.*:RnnetGolden.*' 2>&1) || { echo "$out"; exit 1; }
    echo "$out" | grep -E 'int8 kernels on this machine|PASSED'
    case "$cpu" in
      cortex-a72) echo "$out" | grep -q 'neondot' && { echo "unexpected neondot on $cpu"; exit 1; } ;;
      *) echo "$out" | grep -q 'neon neondot' || { echo "neondot missing on $cpu"; exit 1; } ;;
    esac
  done
fi

if [ "$package" = 1 ]; then
  sh "$repo/scripts/arm64-package.sh" "$build" "$sysroot"
fi
echo "arm64 tests passed"
