#!/usr/bin/env bash
# Relative L1 against a reference image for several renderers and wall-time
# budgets (docs/experiments.md, "Error against wall time"): writes PREFIX.csv
# and PREFIX.svg.
#   scripts/error_vs_time.sh REFERENCE.exr PREFIX [TIMES...]
# The scene is the Cornell box at 256², seed 1, all threads. Wall time is the
# whole process, scene set-up included.
set -euo pipefail
cd "$(dirname "$0")/.."
ref=$1
prefix=$2
shift 2
times=("$@")
[ ${#times[@]} -gt 0 ] || times=(1 2 4 8 16 32)
bin=build/release/apps/raybundle
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

declare -A configs=(
  ["bundle (default)"]=""
  ["bundle --final-gather on"]="--final-gather on"
  ["bundle --final-gather on --final-gather-from 0"]="--final-gather on --final-gather-from 0 --final-gather-shrink 100"
  ["bundle (fixed item buffer: --eye-retrace-every 0)"]="--eye-retrace-every 0"
  ["bundle (one 408² map; patch shadow rays every iteration)"]="--transfer-map-resolution 408 --patch-direct-every 1 --eye-retrace-every 0"
  ["bundle (defaults before issue 11)"]="--gather patch --sequence pcg --average-direct off --eye-direct-every 1 --split-contacts off --max-edge-fraction 0 --final-gather off --eye-retrace-every 0"
  ["bundle pure (--direct bundle)"]="--direct bundle"
  ["path tracer"]="--method path"
)
# RB_LABELS: a |-separated subset of the labels above (default: all). Labels
# hold no comma: they are a CSV field.
IFS='|' read -r -a labels <<< "${RB_LABELS:-bundle (default)|bundle (fixed item buffer: --eye-retrace-every 0)|bundle (defaults before issue 11)|bundle pure (--direct bundle)|path tracer}"
echo "method,time_budget_s,wall_s,rel_l1" > "$tmp/out.csv"
for label in "${labels[@]}"; do
  for t in "${times[@]}"; do
    start=$(date +%s%N)
    # shellcheck disable=SC2086
    "$bin" render cornell --resolution 256x256 --seed 1 --time "$t" ${configs[$label]} -o "$tmp/img.exr" --quiet
    end=$(date +%s%N)
    l1=$("$bin" compare "$tmp/img.exr" "$ref" | awk '/relative L1/ {print $3}')
    ms=$(( (end - start) / 1000000 ))
    printf '%s,%s,%d.%03d,%s\n' "$label" "$t" $((ms / 1000)) $((ms % 1000)) "$l1" >> "$tmp/out.csv"
  done
done
cp "$tmp/out.csv" "$prefix.csv"
"$bin" plot "$prefix.csv" --x wall_s --y rel_l1 --group method \
  --title "Cornell box 256², relative L1 against a 32k-spp path-traced reference" -o "$prefix.svg"
echo "wrote $prefix.csv and $prefix.svg"
