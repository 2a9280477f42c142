#!/usr/bin/env bash
# The budget study: the same tuning (examples/tune_mpc_weights.yaml, C5 on HyQReal) by four
# NLopt algorithms with the same evaluation budget; best objective against evaluations in
# one figure, tune_budget.png.
#   examples/tune_budget.sh [TROTLAB] [OUT_DIR] [EVALUATIONS]
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
TROTLAB=${1:-$HERE/../build/trotlab}
OUT=${2:-out/tune_budget}
EVALS=${3:-60}
ALGORITHMS=(LN_BOBYQA LN_SBPLX GN_CRS2_LM GN_ISRES)
mkdir -p "$OUT"
logs=()
for a in "${ALGORITHMS[@]}"; do
  "$TROTLAB" tune --config "$HERE/tune_mpc_weights.yaml" --algorithm "$a" --max-evals "$EVALS" \
    --out "$OUT/$a" --jobs 2 >"$OUT/$a.txt"
  logs+=("$OUT/$a/tune_log.csv")
  echo "$a: $(head -n 1 "$OUT/$a.txt")"
done
gnuplot -e "csvs='${logs[*]}'; names='${ALGORITHMS[*]}'; title='C5 on HyQReal, MPC weights: best objective against evaluations ($EVALS each)'; out='$OUT/tune_budget.png'" \
  "$HERE/../plots/tune_budget.gp"
echo "figure: $OUT/tune_budget.png"
