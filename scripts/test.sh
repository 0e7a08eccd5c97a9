#!/usr/bin/env bash
# Installs what is missing, builds with warnings as errors, and runs the whole test suite (the
# README's second command, and CI's); then builds the unit tests with the address and
# undefined-behaviour sanitizers into build-asan/ and runs them there. FZ_SKIP_SANITIZE=1 skips
# the sanitizer part (e.g. for a quick local check).
set -euo pipefail
cd "$(dirname "$0")/.."
FZ_WERROR=ON scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600

if [[ "${FZ_SKIP_SANITIZE:-0}" != 1 ]]; then
  # The libraries' unit tests with ASan + UBSan (any report fails the test that triggered it); the
  # tests that run the program on whole cases are the suite's, above, and would take too long.
  unit_tests=(fz_dem_unit_tests fz_plug_unit_tests)
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFZ_SANITIZE=ON \
        >/dev/null
  cmake --build build-asan -j "$jobs" --target "${unit_tests[@]}"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 600 -L '^unit/(dem|plug)$'
fi
