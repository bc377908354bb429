#!/usr/bin/env bash
# The start-up transient of many short chains (docs/experiments.md, "Many
# short chains against one long one"): N chains of n/N iterations each, run
# one by one with --rank and merged, against one chain of n, all against a
# reference. Prints CSV: chains, iterations per chain, burn-in, seed,
# relative L1, and the image total's signed relative error.
#   scripts/chains_vs_one.sh REFERENCE.exr ITERATIONS "CHAINS..." "BURN-INS..." "SEEDS..." [render flags]
# The reference's size is the render's (--resolution WxH in the flags).
set -euo pipefail
ref=$(realpath "$1") n=$2 chainsList=$3 burnIns=$4 seeds=$5
cd "$(dirname "$0")/.."
shift 5
bin=build/release/apps/raybundle
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
size=$("$bin" info "$ref" | awk '/^image/ {split($3, s, "x"); print s[1]}')
echo "chains,iterations_per_chain,burn_in,seed,rel_l1,total_rel"
for chains in $chainsList; do
  for burn in $burnIns; do
    for seed in $seeds; do
      per=$(( n / chains ))
      parts=()
      for ((r = 0; r < chains; ++r)); do
        "$bin" render cornell "$@" --seed "$seed" --rank "$r" --iterations $(( per + burn )) --burn-in "$burn" \
          -q -o "$tmp/part-$r.exr"
        parts+=("$tmp/part-$r.exr")
      done
      "$bin" merge "${parts[@]}" -q -o "$tmp/merged.exr"
      json=$("$bin" compare "$tmp/merged.exr" "$ref" --json --blocks "$size")
      l1=$(echo "$json" | awk -F': ' '/"relative_l1"/ {gsub(",", "", $2); print $2}')
      total=$(echo "$json" | awk -F': ' '/"relative"/ {gsub(",", "", $2); print $2}')
      echo "$chains,$per,$burn,$seed,$l1,$total"
      rm -f "$tmp"/part-*.exr
    done
  done
done
