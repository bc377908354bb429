#!/usr/bin/env bash
# Fresh machine to a full test run: install dependencies; build what the slow,
# Python and MPI (mpirun -np 2) tests need in the optimized configuration
# (target rb_slow_suite) and run them there while the sanitizer build
# (AddressSanitizer + UndefinedBehaviorSanitizer, clang, warnings as errors,
# the benchmarks included) compiles; run every other test in that build; then
# fuzz each scene reader for 30 s in it (docs/reliability.md). The optimized
# build of everything is `scripts/build.sh release`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release --target rb_slow_suite
# The slow tests run while the sanitizer build compiles: each phase alone
# leaves a core idle at its tail (the last long test, the last links), so
# together they finish sooner. Their output is printed once they are done.
slow_log=build/release/slow-tests.log
(cd build/release && ctest --output-on-failure -j "$(nproc)" -L 'slow|python|mpi') > "$slow_log" 2>&1 &
slow_pid=$!
trap 'kill "$slow_pid" 2> /dev/null || true' EXIT
scripts/build.sh asan
slow_status=0
wait "$slow_pid" || slow_status=$?
cat "$slow_log"
[ "$slow_status" -eq 0 ] || { echo "test.sh: the slow tests failed (exit $slow_status)" >&2; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build/asan && ctest --output-on-failure -j "$(nproc)" -LE 'slow|python|mpi')
RB_FUZZ_JOBS="$(nproc)" scripts/fuzz.sh 30
