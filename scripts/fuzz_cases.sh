#!/usr/bin/env bash
# The full case fuzzer: FZ_FUZZ_CASES mutated cases (default 3000) from the schema, seed
# FZ_FUZZ_SEED (default 1), each judged by `feedzone check` and by the set-up of `feedzone run`
# (tests/integration/test_case_fuzz.cpp; ctest runs a seeded subset of 150).
#   scripts/fuzz_cases.sh [CASES] [SEED]
set -euo pipefail
cd "$(dirname "$0")/.."
export FZ_FUZZ_CASES=${1:-3000} FZ_FUZZ_SEED=${2:-1} FZ_FUZZ_BINARY_CASES=${FZ_FUZZ_BINARY_CASES:-200}
export OMP_NUM_THREADS=1
build/tests/fz_integration_tests --gtest_filter='CaseFuzz.*'
