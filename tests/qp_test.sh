#!/usr/bin/env bash
# `trotlab qp solve` on exported QPs: the three solvers reach the same optimum (the stage
# form's objective agrees to 1e-8 relative), the solution file is written, and bad inputs are
# refused (exit 2, one line, nothing written).
#
# usage: qp_test.sh TROTLAB_BINARY SCRATCH_DIR
set -u
TROTLAB=${1:?usage: qp_test.sh TROTLAB_BINARY SCRATCH_DIR}
SCRATCH=${2:?scratch dir}
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$SCRATCH
# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

for form in condensed sparse; do
  expect_exit 0 "$TROTLAB" rollout --robot hyqreal --controller C5 --vf 0.5 --duration 0.6 \
    --settle 0.2 --mpc-samples 10 --mpc-formulation $form --export-qp 0.6 --out "$T/$form"
  Q=$T/$form/mpc_qp.json
  check "$form: the export has the stage structure" grep -q '"stage_qp"' "$Q"
  objectives=()
  for solver in dense sparse-ipm riccati-ipm; do
    expect_exit 0 "$TROTLAB" qp solve "$Q" --solver $solver --repeat 3 --out "$T/$form-$solver.json"
    check "$form/$solver: solved" contains "$LAST_OUT" "status: solved"
    check "$form/$solver: KKT residuals printed" contains "$LAST_OUT" "kkt: stationarity"
    check "$form/$solver: median time printed" contains "$LAST_OUT" "time: median"
    check "$form/$solver: solution written" grep -q '"status": *"solved"' "$T/$form-$solver.json"
    objectives+=("$(sed -n 's/^objective_stage_form: \([^ ]*\).*/\1/p' "$LAST_OUT")")
  done
  check "$form: the solvers agree on the optimum (${objectives[*]})" python3 -c "
import sys
v = [float(x) for x in sys.argv[1:]]
sys.exit(0 if len(v) == 3 and max(abs(a - v[2]) for a in v) <= 1e-8 * (1 + abs(v[2])) else 1)" "${objectives[@]}"
done

# Bad input.
Q=$T/sparse/mpc_qp.json
expect_rejected "$T/x.json" "$TROTLAB" qp solve "$T/absent.json" --out "$T/x.json"
expect_rejected "$T/x.json" "$TROTLAB" qp solve "$Q" --solver qpoases --out "$T/x.json"
expect_rejected "$T/x.json" "$TROTLAB" qp solve "$Q" --repeat 0 --out "$T/x.json"
echo '{"formulation": "sparse", "H": {"rows": 2, "cols": 2, "triplets": [[0, 5, 1.0]]}}' >"$T/bad.json"
expect_rejected "$T/x.json" "$TROTLAB" qp solve "$T/bad.json" --out "$T/x.json"
check "a bad index is named" contains "$LAST_ERR" "outside"
head -c 5000 "$Q" >"$T/cut.json"
expect_rejected "$T/x.json" "$TROTLAB" qp solve "$T/cut.json" --out "$T/x.json"
python3 - "$Q" "$T/old.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
del d["stage_qp"]
json.dump(d, open(sys.argv[2], "w"))
PY
expect_rejected "$T/x.json" "$TROTLAB" qp solve "$T/old.json" --solver riccati-ipm --out "$T/x.json"
check "an export without stages names what is missing" contains "$LAST_ERR" "stage_qp"
expect_exit 0 "$TROTLAB" qp solve "$T/old.json" --solver sparse-ipm

echo "qp_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
