#!/usr/bin/env bash
# Each configuration tuned with the same budget, then the compensation study's separate runs
# and the push study, untuned against tuned: C1-C3 tune examples/tune_pd_gains.yaml (the
# trunk PD gains and the stance impedance), C4-C6 examples/tune_mpc_weights.yaml (the MPC
# weights), 60 evaluations each, HyQ and HyQReal. Writes OUT/tuned_vs_untuned.csv.
#   examples/tuned_studies.sh [TROTLAB] [OUT_DIR]
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
TROTLAB=${1:-$HERE/../build/trotlab}
OUT=${2:-out/tuned_studies}
mkdir -p "$OUT"
spec_of() { case $1 in C1 | C2 | C3) echo tune_pd_gains.yaml ;; *) echo tune_mpc_weights.yaml ;; esac; }
for r in hyq hyqreal; do
  for c in C1 C2 C3 C4 C5 C6; do
    [ -s "$OUT/tune_${r}_$c/best.yaml" ] ||
      "$TROTLAB" tune --config "$HERE/$(spec_of $c)" --set robot=$r --set controller=$c \
        --out "$OUT/tune_${r}_$c" --jobs 2 >"$OUT/tune_${r}_$c.txt"
  done
done
"$TROTLAB" study compensation --config "$HERE/study_compensation.yaml" --out "$OUT/compensation_untuned" >/dev/null
"$TROTLAB" study push --config "$HERE/study_push.yaml" --out "$OUT/push_untuned" >/dev/null
col() { head -n 1 "$1" | tr ',' '\n' | grep -n -x -F "$2" | cut -d: -f1; }
{
  echo "robot,configuration,study,tuned,rms_verr[m/s],rms_roll[rad],rms_pitch[rad],rms_pred_error[m],status"
  for r in hyq hyqreal; do
    for c in C1 C2 C3 C4 C5 C6; do
      "$TROTLAB" study compensation --config "$OUT/tune_${r}_$c/best.yaml" --set rollout.duration=10 \
        --out "$OUT/compensation_${r}_$c" >/dev/null
      for t in untuned tuned; do
        f=$OUT/compensation_untuned/compensation_summary.csv
        [ $t = tuned ] && f=$OUT/compensation_${r}_$c/compensation_summary.csv
        awk -F, -v r=$r -v c=$c -v t=$t -v a="$(col "$f" 'rms_verr[m/s]')" -v b="$(col "$f" 'rms_roll[rad]')" \
          -v p="$(col "$f" 'rms_pitch[rad]')" -v e="$(col "$f" 'rms_pred_error[m]')" -v s="$(col "$f" status)" \
          '$1 == r && $2 == "separate" && $3 == c { print r "," c ",compensation," t "," $a "," $b "," $p "," $e "," $s }' "$f"
      done
    done
  done
  for c in C1 C5; do
    "$TROTLAB" study push --config "$OUT/tune_hyqreal_$c/best.yaml" --set "controllers=[$c]" \
      --set rollout.duration=10 --out "$OUT/push_$c" >/dev/null
    for t in untuned tuned; do
      f=$OUT/push_untuned/push_summary.csv
      [ $t = tuned ] && f=$OUT/push_$c/push_summary.csv
      awk -F, -v c=$c -v t=$t '$2 == c && $4 == "all" { print $1 "," c ",push," t "," $9 "," $11 "," $13 "," $6 "," $3 }' "$f"
    done
  done
} >"$OUT/tuned_vs_untuned.csv"
column -s, -t "$OUT/tuned_vs_untuned.csv"
