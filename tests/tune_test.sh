#!/usr/bin/env bash
# End-to-end checks of `trotlab tune`: outputs, best.yaml replays the logged metrics, resume
# after SIGKILL gives the uninterrupted tuning byte for byte, --max-evals, bad specs.
#
# usage: tune_test.sh TROTLAB_BINARY SCRATCH_DIR
set -u
TROTLAB=${1:?usage: tune_test.sh TROTLAB_BINARY SCRATCH_DIR}
SCRATCH=${2:?scratch dir}
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$SCRATCH
# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

cat >"$T/tune.yaml" <<'EOS'
settings:
  robot: hyq
  controller: C1
  command: {vf: 0.4}
  rollout: {duration: 0.8, settle: 0.2, ramp: 0.2}
scenarios:
  - name: flat
  - name: push
    set: {pushes: ["300@0.7+0.1"]}
parameters:
  - {key: trunk.kp_rp, min: 100, max: 4000, scale: log}
  - {keys: [trunk.kd_rp], min: 10, max: 400, scale: log}
objective:
  metrics: {rms_verr: 1, rms_pitch: 0.5}
algorithm: {name: LN_BOBYQA, max_evals: 10}
validation:
  scenarios:
    - name: side
      set: {pushes: ["300@0.7+0.1@body:0,1,0"]}
  seeds: [3]
EOS
S=$T/tune.yaml
expect_exit 0 "$TROTLAB" tune --config "$S" --out "$T/ref" --jobs 2
for f in tune_log.csv tune_runs.csv best.yaml validation.csv settings.yaml tune_cache.csv; do
  check "tune writes $f" test -s "$T/ref/$f"
done
check "tune plots tune.png" test -s "$T/ref/tune.png"
check "the initial point costs 1" test "$(sed -n 2p "$T/ref/tune_log.csv" | cut -d, -f2)" = "1"
check "tune_log.csv: the initial point and at most 10 more" test "$(($(wc -l <"$T/ref/tune_log.csv") - 1))" -le 11
check "the summary prints the validation" contains "$LAST_OUT" "validation"
# best.yaml replays the logged objective: each scenario's rollout with it gives the metrics
# the objective was computed from (hence the same objective), byte for byte.
best=$(awk -F, 'NR > 1 && $2 == $3 { e = $1 } END { print e }' "$T/ref/tune_log.csv")
logged() {  # logged SCENARIO METRIC: the best evaluation's value
  awk -F, -v e="$best" -v s="$1" -v m="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == m) c = i }
    NR > 1 && $1 == e && $2 == s { print $c }' "$T/ref/tune_runs.csv"
}
replayed() { sed -n "s/^$2: \([^ ]*\) .*/\1/p" "$1/summary.yaml"; }
expect_exit 0 "$TROTLAB" rollout --config "$T/ref/best.yaml" --out "$T/replay_flat"
expect_exit 0 "$TROTLAB" rollout --config "$T/ref/best.yaml" --set 'pushes=[300@0.7+0.1]' --out "$T/replay_push"
for sc in flat push; do
  for m in rms_verr rms_pitch; do
    a=$(logged "$sc" "$m[$( [ $m = rms_verr ] && echo m/s || echo rad )]")
    b=$(replayed "$T/replay_$sc" "$m")
    check "best.yaml replays $sc $m ($a = $b)" test -n "$a" -a "$a" = "$b"
  done
done
# Resume after SIGKILL: the same log and best.yaml as the uninterrupted tuning.
D=$T/killed
"$TROTLAB" tune --config "$S" --out "$D" --jobs 1 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do
  [ -f "$D/tune_cache.csv" ] && [ "$(wc -l <"$D/tune_cache.csv")" -ge 7 ] && break
  sleep 0.05
done
kill -s KILL "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
check "SIGKILL: no tune_log.csv before the tuning finished" test ! -e "$D/tune_log.csv"
expect_exit 2 "$TROTLAB" tune --config "$S" --out "$D"
check "a second tuning into the folder names --resume" contains "$LAST_ERR" "resume"
expect_exit 0 "$TROTLAB" tune --config "$S" --out "$D" --resume --jobs 2
for f in tune_log.csv validation.csv; do
  check "SIGKILL, then --resume: $f as uninterrupted" cmp -s "$T/ref/$f" "$D/$f"
done
check "SIGKILL, then --resume: best.yaml's tree as uninterrupted" \
  cmp -s <(sed '/^provenance:/,/^  finished_utc/d' "$T/ref/best.yaml") <(sed '/^provenance:/,/^  finished_utc/d' "$D/best.yaml")
sed 's/max: 4000/max: 5000/' "$S" >"$T/changed.yaml"
expect_exit 2 "$TROTLAB" tune --config "$T/changed.yaml" --out "$D" --resume
check "a changed spec is refused on --resume" contains "$LAST_ERR" "another spec"
expect_exit 0 "$TROTLAB" tune --config "$S" --out "$T/short" --max-evals 3
check "--max-evals overrides the spec" test "$(($(wc -l <"$T/short/tune_log.csv") - 1))" -le 4
check "settings.yaml records the overridden budget" contains "$T/short/settings.yaml" "max_evals: 3"

expect_exit 0 "$TROTLAB" tune --config "$S" --out "$T/sbplx" --algorithm LN_SBPLX --max-evals 3 --set robot=hyqreal
check "--algorithm and --set robot are recorded" contains "$T/sbplx/settings.yaml" "name: LN_SBPLX"
check "--set robot is the tuned robot" contains "$T/sbplx/best.yaml" "robot: hyqreal"
expect_rejected "$T/bad_alg_flag" "$TROTLAB" tune --config "$S" --out "$T/bad_alg_flag" --algorithm NOPE

bad() {  # bad NAME 'spec text': refused with exit 2 and nothing written
  printf '%b' "$2" >"$T/bad_$1.yaml"
  expect_rejected "$T/bad_$1" "$TROTLAB" tune --config "$T/bad_$1.yaml" --out "$T/bad_$1"
}
OBJ='objective: {metrics: {rms_verr: 1}}\n'
bad unknown_key "parameters:\n  - {key: trunk.kp_nothing, min: 1, max: 2}\n$OBJ"
bad lo_hi "parameters:\n  - {key: trunk.kp_rp, min: 200, max: 100}\n$OBJ"
bad log_zero "parameters:\n  - {key: trunk.kp_rp, min: 0, max: 100, scale: log}\n$OBJ"
bad algorithm "parameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n${OBJ}algorithm: {name: LN_NOSUCH}\n"
bad gradient "parameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n${OBJ}algorithm: {name: LD_LBFGS}\n"
bad empty_scenarios "scenarios: []\nparameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n$OBJ"
bad non_numeric "parameters:\n  - {key: mpc.formulation, min: 0, max: 1}\n$OBJ"
bad init_outside "parameters:\n  - {key: trunk.kp_rp, min: 1000, max: 2000}\n$OBJ"
bad no_params "parameters: []\n$OBJ"
bad metric "parameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\nobjective: {metrics: {rms_nothing: 1}}\n"
bad weight "parameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\nobjective: {metrics: {rms_verr: -1}}\n"
bad twice "parameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n$OBJ"
bad constraint "parameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n${OBJ}constraints: [{metric: nothing, max: 1}]\n"
bad no_objective "parameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n"
bad top_key "parameterz: []\n"
bad log_mpc "settings: {controller: C5, rollout: {log_mpc: true}}\nparameters:\n  - {key: trunk.kp_rp, min: 100, max: 1000}\n$OBJ"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
