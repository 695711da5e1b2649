#!/usr/bin/env bash
# Sets up the dependencies, builds in build/ and runs the default test suite (ctest label "unit").
# Usage: scripts/run-tests.sh [--sanitize]   (--sanitize: ASan+UBSan build in build-sanitize/)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
build=build
flags=(-DRIG_WERROR=ON)
if [ "${1:-}" = "--sanitize" ]; then
  build=build-sanitize
  # -Werror stays on the normal build only: with ASan instrumentation GCC 12 raises false
  # maybe-uninitialized warnings inside libstdc++ (std::regex), which are not our code's.
  flags=(-DRIG_WERROR=OFF -DRIG_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRIG_BUILD_BENCHMARKS=OFF)
fi
cmake -S . -B "$build" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)"
retry=()
if [ "$build" = build-sanitize ]; then
  # LeakSanitizer's stop-the-world tracer itself sometimes crashes at process exit ("Tracer
  # caught signal 11 ... LeakSanitizer has encountered a fatal error", google/sanitizers#1353)
  # after a test has passed; a test that fails under the sanitizers gets four more runs (fresh-
  # clone CI runs on 2026-12-12 saw the tracer crash twice in a row after BoardDetectionTest
  # passed, in two sessions), so only that crash is forgiven, not a failure that repeats. The
  # normal build gets no retry.
  retry=(--repeat until-pass:5)
fi
ctest --test-dir "$build" -L unit --output-on-failure -j "$(nproc)" --timeout 600 "${retry[@]}"
