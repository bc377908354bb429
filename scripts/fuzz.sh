#!/usr/bin/env bash
# Fuzzes the scene readers with libFuzzer: builds the fuzz_* programs of the
# asan configuration (clang-15, libfuzzer-15-dev), then runs each target for SECONDS (default 60)
# from a copy of its seed corpus in fuzz/corpus/<target>/. New crashes are
# written to build/asan/findings/<target>/; add each, once fixed, to the
# corpus so the normal suite replays it (fuzz/corpus_test.cpp). Each target's
# dictionary of its format's keywords is fuzz/dict/<target>.dict.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     targets: json obj ply bpt gltf pbrt
# With RB_FUZZ_JOBS=2, two targets run at a time (CI does, for 30 s each).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(json obj ply bpt gltf pbrt)
scripts/build.sh asan $(printf -- "--target fuzz_%s " "${targets[@]}") > /dev/null
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
fuzz_one() {
  local t="$1" work="build/asan/fuzz-corpus/$1" findings="build/asan/findings/$1" dict=()
  mkdir -p "$work" "$findings"
  cp -n fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict")
  # -rss_limit_mb: a reader that allocates without bound is a finding too.
  # -seed: the same mutations in every run; only how far it gets varies.
  "build/asan/fuzz/fuzz_$t" "$work" -seed=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 "${dict[@]}" -artifact_prefix="$findings/" -print_final_stats=1 > "build/asan/fuzz-$t.log" 2>&1
  local rc=$?
  echo "fuzz.sh: $t for ${seconds}s: $(ls "$findings" | wc -l) findings, $(grep -o 'stat::number_of_executed_units: *[0-9]*' "build/asan/fuzz-$t.log" | grep -o '[0-9]*$') runs, $(grep -o 'cov: [0-9]*' "build/asan/fuzz-$t.log" | tail -1)"
  [ $rc -eq 0 ] || { tail -n 30 "build/asan/fuzz-$t.log"; return 1; }
}
jobs="${RB_FUZZ_JOBS:-1}" status=0
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
  pids=()
  for t in "${targets[@]:i:jobs}"; do fuzz_one "$t" & pids+=($!); done
  for p in "${pids[@]}"; do wait "$p" || status=1; done
done
exit $status
