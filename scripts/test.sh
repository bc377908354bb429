#!/usr/bin/env bash
# Fresh machine to a full test run: install dependencies, build the optimized
# configuration and run every test, then build with AddressSanitizer +
# UndefinedBehaviorSanitizer and run the unit and statistical tests again there
# (the slow label only runs optimized).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
(cd build/release && ctest --output-on-failure -j "$(nproc)")
scripts/build.sh asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build/asan && ctest --output-on-failure -j "$(nproc)" -LE slow)
