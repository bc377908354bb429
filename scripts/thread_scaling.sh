#!/usr/bin/env bash
# Speed-up of each phase from one thread to two (issue 13's goal 4,
# docs/performance.md, "Threads"): runs the bench_bundle benchmarks that
# FILTER picks, at threads:1 and threads:2, REPS times each in a random
# interleaved order, and prints per phase the median times and their ratio.
#   scripts/thread_scaling.sh [FILTER] [REPS]
# FILTER is a regex over the names without the threads argument, e.g.
# 'SphereFlake/.*/pureBundle:1/gather:0' (the default). Interleaving matters
# here: this machine's speed drifts by a quarter within minutes, and the
# benchmarks' own order (all of threads:1, then all of threads:2) would put
# that drift into the ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
filter=${1:-'SphereFlake/.*/pureBundle:1/gather:0'}
reps=${2:-6}
bench=build/release/bench/bundle/bench_bundle
[ -x "$bench" ] || { echo "thread_scaling.sh: $bench not built (scripts/build.sh release)" >&2; exit 2; }
# threads:[12] in place of the filter's first "/.*/" (the threads argument).
name=$(printf '%s' "$filter" | sed 's|/\.\*/|/threads:[12]/|')
json=$(mktemp)
trap 'rm -f "$json"' EXIT
"$bench" --benchmark_filter="$name" --benchmark_repetitions="$reps" \
  --benchmark_enable_random_interleaving=true --benchmark_min_time=0.5 \
  --benchmark_format=json >"$json"
python3 - "$json" <<'EOF'
import json, re, statistics, sys
runs = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") != "iteration":
        continue
    m = re.search(r"threads:(\d+)", b["name"])
    case = re.sub(r"threads:\d+/?", "", b["run_name"])
    runs.setdefault(case, {}).setdefault(int(m.group(1)), []).append(b)
for case, by in sorted(runs.items()):
    if 1 not in by or 2 not in by:
        continue
    print(case)
    print(f"  {'phase':<10} {'1 thread':>10} {'2 threads':>10} {'ratio':>7}   (ms, medians of {len(by[1])} and {len(by[2])})")
    for key, label in [("real_time", "iteration"), ("raster_ms", "raster"), ("transfer_ms", "transfer"),
                       ("reflect_ms", "reflection"), ("image_ms", "image"), ("direct_ms", "direct")]:
        one = statistics.median(r[key] for r in by[1])
        two = statistics.median(r[key] for r in by[2])
        if two > 0:
            print(f"  {label:<10} {one:10.3f} {two:10.3f} {one / two:7.2f}")
EOF
