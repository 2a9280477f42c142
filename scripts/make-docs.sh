#!/usr/bin/env bash
# `make docs`: reruns the README's studies with their shipped configs and copies each one's
# figure into docs/figures/, where the README shows them. The sweeps and tunings (the
# longest runs) too, unless DOCS_SWEEPS=0.
#   scripts/make-docs.sh TROTLAB [OUT_DIR]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
TROTLAB=$(realpath "${1:?usage: make-docs.sh TROTLAB [OUT_DIR]}")
cd "$ROOT"
OUT=${2:-out/docs}  # relative to the repository (the replay's panel shows the run's path)
OUT_ABS=$(realpath -m "$OUT")
FIG=$ROOT/docs/figures
mkdir -p "$OUT" "$FIG"
step() { echo "docs: $*" >&2; }
keep() { cp "$1" "$FIG/$2"; echo "  docs/figures/$2" >&2; }

step "leg-inertia study"
"$TROTLAB" leg-inertia --config examples/leg_inertia.yaml --out "$OUT/leg_inertia" >/dev/null
keep "$OUT/leg_inertia/leg_inertia.png" leg_inertia.png

step "compensation study"
"$TROTLAB" study compensation --config examples/study_compensation.yaml --jobs 2 \
  --out "$OUT/compensation" >/dev/null
keep "$OUT/compensation/compensation_bars.png" compensation_bars.png
keep "$OUT/compensation/compensation_hyqreal.png" compensation_hyqreal.png
keep "$OUT/compensation/compensation_disturbance.png" compensation_disturbance.png
keep "$OUT/compensation/hyq_protocol_rollout.png" hyq_protocol_rollout.png

step "push study"
"$TROTLAB" study push --config examples/study_push.yaml --jobs 2 --out "$OUT/push" >/dev/null
keep "$OUT/push/push_bars.png" push_bars.png
keep "$OUT/push/push.png" push.png

step "model-mismatch study"
"$TROTLAB" study mismatch --config examples/study_mismatch.yaml --jobs 2 --out "$OUT/mismatch" >/dev/null
keep "$OUT/mismatch/mismatch_bars.png" mismatch_bars.png
keep "$OUT/mismatch/mismatch_hyq.png" mismatch_hyq.png

step "terrain study"
"$TROTLAB" study terrain --config examples/study_terrain.yaml --jobs 2 --out "$OUT/terrain" >/dev/null
keep "$OUT/terrain/terrain.png" terrain.png

step "margin study"
"$TROTLAB" study margin --config examples/study_margin.yaml --out "$OUT/margin" >/dev/null
keep "$OUT/margin/margin.png" margin.png

step "rollouts: pushes, one MPC solve against what happened, the 3D replay"
"$TROTLAB" rollout --config examples/rollout_push.yaml --out "$OUT/rollout_push" >/dev/null
keep "$OUT/rollout_push/rollout.png" rollout.png
"$TROTLAB" rollout --config examples/rollout_mpc.yaml --mpc-log --out "$OUT/rollout_mpc" >/dev/null
keep "$OUT/rollout_mpc/mpc_prediction.png" mpc_prediction.png
"$TROTLAB" rollout --robot hyqreal --controller C1 --vf 0.5 --duration 6 --push 700@3.0+0.1 \
  --switch C5@4.0 --mpc-log --out "$OUT/rollout_replay" --replay >/dev/null
if command -v chromium >/dev/null 2>&1; then
  chromium --headless --no-sandbox --disable-dev-shm-usage --enable-unsafe-swiftshader \
    --use-angle=swiftshader --window-size=1200,700 --hide-scrollbars --virtual-time-budget=3000 \
    --user-data-dir="$OUT/chromium-profile" --screenshot="$OUT_ABS/replay.png" \
    "file://$OUT_ABS/rollout_replay/replay.html#t=3.06&pause=1" >/dev/null 2>&1
  keep "$OUT/replay.png" replay.png
fi

if [ "${DOCS_SWEEPS:-1}" != 0 ]; then
  step "sweeps (the longest part; DOCS_SWEEPS=0 skips them)"
  "$TROTLAB" sweep --config examples/sweep_mpc_horizon.yaml --jobs 2 --out "$OUT/sweep_horizon" >/dev/null
  keep "$OUT/sweep_horizon/sweep_pareto.png" sweep_horizon_pareto.png
  keep "$OUT/sweep_horizon/sweep_rms_verr.png" sweep_horizon_rms_verr.png
  "$TROTLAB" sweep --config examples/sweep_mpc_weights.yaml --jobs 2 --out "$OUT/sweep_weights" >/dev/null
  keep "$OUT/sweep_weights/sweep_rms_verr.png" sweep_weights_rms_verr.png
  keep "$OUT/sweep_weights/sweep_rms_pitch.png" sweep_weights_rms_pitch.png
  "$TROTLAB" sweep --config examples/sweep_margin.yaml --jobs 2 --out "$OUT/sweep_margin" >/dev/null
  keep "$OUT/sweep_margin/sweep_crossed.png" sweep_margin_crossed.png
  keep "$OUT/sweep_margin/sweep_mean_feasible_footholds.png" sweep_margin_feasible.png
  step "tunings"
  "$TROTLAB" tune --config examples/tune_mpc_weights.yaml --jobs 2 --out "$OUT/tune_mpc" >/dev/null
  keep "$OUT/tune_mpc/tune.png" tune_mpc_hyqreal.png
  examples/tune_budget.sh "$TROTLAB" "$OUT/tune_budget" >/dev/null
  keep "$OUT/tune_budget/tune_budget.png" tune_budget.png
fi
step "done: $FIG"
