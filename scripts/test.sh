#!/usr/bin/env bash
# Fresh machine to a full test run: install dependencies; build the optimized
# configuration and run the slow, Python and MPI (mpirun -np 2) tests there; build with
# AddressSanitizer + UndefinedBehaviorSanitizer (clang) and run every other test
# there; then fuzz each scene reader for 30 s in that build (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
(cd build/release && ctest --output-on-failure -j "$(nproc)" -L 'slow|python|mpi')
scripts/build.sh asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build/asan && ctest --output-on-failure -j "$(nproc)" -LE 'slow|python|mpi')
RB_FUZZ_JOBS="$(nproc)" scripts/fuzz.sh 30
