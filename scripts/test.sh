#!/usr/bin/env bash
# Fresh machine to a full test run: install dependencies; build what the slow,
# Python and MPI (mpirun -np 2) tests need in the optimized configuration
# (target rb_slow_suite) and run them there; build everything with
# AddressSanitizer + UndefinedBehaviorSanitizer (clang, warnings as errors, the
# benchmarks included) and run every other test there; then fuzz each scene
# reader for 30 s in that build (docs/reliability.md). The optimized build of
# everything is `scripts/build.sh release`.
set -euo pipefail
cd "$(dirname "$0")/.."
# A build from scratch: the libraries and the CLI compile in batches (RB_UNITY_BUILD).
export RB_UNITY_BUILD=ON
scripts/setup.sh
scripts/build.sh release --target rb_slow_suite
(cd build/release && ctest --output-on-failure -j "$(nproc)" -L 'slow|python|mpi')
scripts/build.sh asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build/asan && ctest --output-on-failure -j "$(nproc)" -LE 'slow|python|mpi')
RB_FUZZ_JOBS="$(nproc)" scripts/fuzz.sh 30
