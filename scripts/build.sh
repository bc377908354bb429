#!/usr/bin/env bash
# Configures and builds one configuration into build/<config>:
#   release (default): optimized, warnings are errors
#   asan:              clang-15 with AddressSanitizer + UndefinedBehaviorSanitizer,
#                      -O1 -g1 (line tables: reports keep file:line), the tests, the
#                      benchmarks (compiled, not run: timings under ASan mean nothing), and
#                      the libFuzzer programs of the scene readers (fuzz_*, which
#                      scripts/fuzz.sh runs; the code is instrumented for them). Not the
#                      slow and MPI test programs: they run in the optimized build.
#                      clang compiles this configuration about 1.8x faster than GCC.
# Extra arguments are passed to `cmake --build` (for example --target raybundle).
# Environment: RB_UNITY_BUILD=ON|OFF sets the CMake option of that name.
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
shift || true
case "$config" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release -DRB_WERROR=ON) ;;
  # No Python module under the sanitizers: the interpreter would need libasan preloaded.
  asan)    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DRB_WERROR=ON -DRB_SANITIZE=ON -DRB_FUZZ=ON -DRB_BUILD_BENCH=ON -DRB_BUILD_SLOW_TESTS=OFF
                  -DRB_BUILD_PYTHON=OFF -DCMAKE_CXX_COMPILER=clang++-15 "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1") ;;
  *) echo "build.sh: unknown configuration '$config' (release, asan)" >&2; exit 2 ;;
esac
# RB_UNITY_BUILD=ON in the environment: the libraries and the CLI compile in
# batches, faster from scratch, slower after a one-file change (CI sets it).
if [ -n "${RB_UNITY_BUILD:-}" ]; then flags+=(-DRB_UNITY_BUILD="$RB_UNITY_BUILD"); fi
# Debian's interpreter, which has python3-numpy and python3-pytest, over any
# other python3 earlier on PATH (pyenv, a virtualenv without them).
if [ -x /usr/bin/python3 ]; then flags+=(-DPython_EXECUTABLE=/usr/bin/python3); fi
cmake -S . -B "build/$config" "${flags[@]}" > /dev/null
cmake --build "build/$config" -j "$(nproc)" "$@"
