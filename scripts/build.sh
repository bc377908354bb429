#!/usr/bin/env bash
# Configures and builds one configuration into build/<config>:
#   release (default): optimized, warnings are errors
#   asan:              AddressSanitizer + UndefinedBehaviorSanitizer, -O1 -g1 (line
#                      tables: reports keep file:line, the build is faster than -g)
#   fuzz:              clang-15 with libFuzzer, ASan and UBSan: the fuzz_* programs
#                      of the scene readers (scripts/fuzz.sh runs them)
# Extra arguments are passed to `cmake --build` (for example --target raybundle).
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
shift || true
case "$config" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release -DRB_WERROR=ON) ;;
  # No Python module under the sanitizers: the interpreter would need libasan preloaded.
  asan)    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DRB_WERROR=ON -DRB_SANITIZE=ON -DRB_BUILD_BENCH=OFF
                  -DRB_BUILD_PYTHON=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1") ;;
  fuzz)    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DRB_FUZZ=ON -DRB_BUILD_TESTS=OFF -DRB_BUILD_BENCH=OFF
                  -DRB_BUILD_PYTHON=OFF -DCMAKE_CXX_COMPILER=clang++-15 "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1") ;;
  *) echo "build.sh: unknown configuration '$config' (release, asan, fuzz)" >&2; exit 2 ;;
esac
# Debian's interpreter, which has python3-numpy and python3-pytest, over any
# other python3 earlier on PATH (pyenv, a virtualenv without them).
if [ -x /usr/bin/python3 ]; then flags+=(-DPython_EXECUTABLE=/usr/bin/python3); fi
cmake -S . -B "build/$config" "${flags[@]}" > /dev/null
cmake --build "build/$config" -j "$(nproc)" "$@"
