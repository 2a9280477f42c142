#!/usr/bin/env bash
# Sweep benchmark (bench/sweep_bench.yaml, 48 rollouts): the sweep's own overhead per run
# against the rollout time (--jobs 1, where it is exact), and the runs per second of 2 jobs
# against 1. Two rounds, alternating, so that a slow spell of the machine hits both.
#   bench/sweep_scaling.sh [TROTLAB] [SCRATCH_DIR]
set -euo pipefail
TROTLAB=${1:-build/trotlab}
DIR=${2:-$(mktemp -d)}
mkdir -p "$DIR"
SPEC=$(dirname "${BASH_SOURCE[0]}")/sweep_bench.yaml
rate() { sed -n 's/.*(\([0-9.e+-]*\) runs\/s).*/\1/p' "$1"; }
r1=0 r2=0
for round in 1 2; do
  for j in 1 2; do
    rm -rf "$DIR/j$j"
    "$TROTLAB" sweep --config "$SPEC" --out "$DIR/j$j" --jobs "$j" >"$DIR/j$j.txt" 2>/dev/null
    echo "round $round, $(grep '^timing:' "$DIR/j$j.txt")"
  done
  r1=$(awk -v a="$r1" -v b="$(rate "$DIR/j1.txt")" 'BEGIN { print a + b }')
  r2=$(awk -v a="$r2" -v b="$(rate "$DIR/j2.txt")" 'BEGIN { print a + b }')
done
cmp -s "$DIR/j1/sweep_runs.csv" "$DIR/j2/sweep_runs.csv" && echo "results: --jobs 1 and 2 identical"
awk -v a="$r1" -v b="$r2" -v n="$(nproc)" \
  'BEGIN { printf "runs/s: 1 job %.3f, 2 jobs %.3f: speed-up %.2fx (%d cores)\n", a / 2, b / 2, b / a, n }'
