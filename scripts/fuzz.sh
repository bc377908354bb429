#!/usr/bin/env bash
# Fuzzes the scene readers with libFuzzer: builds the fuzz configuration
# (clang-15, libfuzzer-15-dev), then runs each target for SECONDS (default 60)
# from a copy of its seed corpus in fuzz/corpus/<target>/. New crashes are
# written to build/fuzz/findings/<target>/; add each, once fixed, to the
# corpus so the normal suite replays it (fuzz/corpus_test.cpp). Each target's
# dictionary of its format's keywords is fuzz/dict/<target>.dict.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     targets: json obj ply bpt gltf pbrt
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(json obj ply bpt gltf pbrt)
scripts/build.sh fuzz $(printf -- "--target fuzz_%s " "${targets[@]}") > /dev/null
for t in "${targets[@]}"; do
  work="build/fuzz/corpus/$t" findings="build/fuzz/findings/$t"
  mkdir -p "$work" "$findings"
  cp -n fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  echo "fuzz.sh: $t for ${seconds}s"
  # -rss_limit_mb: a reader that allocates without bound is a finding too.
  dict=(); [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict")
  "build/fuzz/fuzz/fuzz_$t" "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 "${dict[@]}" -artifact_prefix="$findings/" -print_final_stats=1 2>&1 | tail -n 12
done
