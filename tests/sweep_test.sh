#!/usr/bin/env bash
# End-to-end checks of `trotlab sweep`: the results do not depend on --jobs, a sweep's
# settings.yaml reruns it, resume after SIGKILL and SIGINT gives the uninterrupted result
# byte for byte, shards merge into the unsharded result, a run kept with --keep-runs replays
# with `rollout --config`, and bad specs and flags are refused (exit 2, one line, nothing
# written).
#
# usage: sweep_test.sh TROTLAB_BINARY SCRATCH_DIR
set -u

TROTLAB=${1:?usage: sweep_test.sh TROTLAB_BINARY SCRATCH_DIR}
SCRATCH=${2:?scratch dir}
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$SCRATCH
# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

# 2 points x 2 scenarios x 2 controllers x 2 seeds = 16 short runs.
cat >"$T/spec.yaml" <<'EOF'
settings:
  rollout: {duration: 0.8, settle: 0.2, ramp: 0.2}
  command: {vf: 0.3}
robots: [hyq]
controllers: [C1, C5]
seeds: [1, 2]
scenarios:
  - name: flat
  - name: push
    set: {pushes: ["400@0.6+0.1"]}
parameters:
  grid: {gait.step_frequency: [1.4, 1.8]}
EOF
S=$T/spec.yaml

# ---- determinism ------------------------------------------------------------------------
expect_exit 0 "$TROTLAB" sweep --config "$S" --out "$T/ref" --jobs 1
check "sweep writes sweep_runs.csv with 16 runs" test "$(($(wc -l <"$T/ref/sweep_runs.csv") - 1))" -eq 16
check "sweep_points.csv: 8 groups" test "$(($(wc -l <"$T/ref/sweep_points.csv") - 1))" -eq 8
for f in sweep_timing.csv sweep_pareto.csv settings.yaml sweep_journal.csv; do
  check "sweep writes $f" test -s "$T/ref/$f"
done
for m in rms_verr rms_pitch rms_pred_error fall_rate; do
  check "sweep plots $m" test -s "$T/ref/sweep_$m.png"
done
check "sweep_runs.csv names its units" grep -q "gait.step_frequency\[Hz\]" "$T/ref/sweep_runs.csv"
check "sweep_runs.csv holds every metric" grep -q "rms_pred_error_RH\[m\]" "$T/ref/sweep_runs.csv"
check "not a terminal: one summary line on stderr" test "$(wc -l <"$LAST_ERR")" -eq 1
check "the summary line counts the runs" contains "$LAST_ERR" "16/16 runs"
for j in 2 4; do
  expect_exit 0 "$TROTLAB" sweep --config "$S" --out "$T/jobs$j" --jobs "$j"
  check "--jobs $j gives the results of --jobs 1" same_results "$T/ref" "$T/jobs$j"
done
expect_exit 0 "$TROTLAB" sweep --config "$T/ref/settings.yaml" --out "$T/replay" --jobs 2
check "a sweep's settings.yaml reruns it byte for byte" same_results "$T/ref" "$T/replay"
check "the rerun has the same spec hash" test \
  "$(grep spec_sha256 "$T/ref/settings.yaml")" = "$(grep spec_sha256 "$T/replay/settings.yaml")"

# ---- resume -----------------------------------------------------------------------------
expect_exit 2 "$TROTLAB" sweep --config "$S" --out "$T/ref"
check "a second sweep into a sweep's folder names --resume" contains "$LAST_ERR" "resume"
expect_exit 0 "$TROTLAB" sweep --config "$S" --out "$T/ref" --resume
check "--resume of a finished sweep changes nothing" same_results "$T/replay" "$T/ref"
for sig in KILL TERM; do
  D=$T/killed_$sig
  "$TROTLAB" sweep --config "$S" --out "$D" --jobs 1 >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 200); do  # until a few rows are in the journal
    [ -f "$D/sweep_journal.csv" ] && [ "$(wc -l <"$D/sweep_journal.csv")" -ge 5 ] && break
    sleep 0.05
  done
  kill -s "$sig" "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  rows=$(($(wc -l <"$D/sweep_journal.csv") - 1))
  check "$sig: the journal kept the finished runs ($rows)" test "$rows" -ge 4 -a "$rows" -lt 16
  check "$sig: no summary CSV before the sweep finished" test ! -e "$D/sweep_points.csv"
  if [ "$sig" = TERM ]; then  # (SIGINT is ignored by a script's background jobs)
    check "SIGTERM: no temporary file" test -z "$(find "$D" -name '*.tmp.*')"
  fi
  expect_exit 0 "$TROTLAB" sweep --config "$S" --out "$D" --resume --jobs 2
  check "$sig: --resume ran only the missing runs" contains "$LAST_ERR" "$((16 - rows))/$((16 - rows)) runs"
  check "$sig at run $rows, then --resume: the uninterrupted results byte for byte" same_results "$T/ref" "$D"
done
# A partial last journal line (a write cut by SIGKILL) is dropped, and the run redone.
D=$T/partial
cp -r "$T/ref" "$D"
head -n 10 "$T/ref/sweep_journal.csv" >"$D/sweep_journal.csv"
sed -n 11p "$T/ref/sweep_journal.csv" | head -c 40 >>"$D/sweep_journal.csv"
rm "$D/sweep_points.csv"
expect_exit 0 "$TROTLAB" sweep --config "$S" --out "$D" --resume
check "a partial journal line is redone" same_results "$T/ref" "$D"
# A changed spec is refused.
sed 's/1.4, 1.8/1.4, 2.0/' "$S" >"$T/spec_changed.yaml"
expect_exit 2 "$TROTLAB" sweep --config "$T/spec_changed.yaml" --out "$T/killed_KILL" --resume
check "a changed spec is refused on --resume" contains "$LAST_ERR" "another spec"

# ---- shards and merge -------------------------------------------------------------------
for i in 1 2 3; do
  expect_exit 0 "$TROTLAB" sweep --config "$S" --out "$T/shard$i" --shard "$i/3" --jobs 1
done
check "a shard writes only its runs" test "$(($(wc -l <"$T/shard1/sweep_runs.csv") - 1))" -eq 6
check "a shard writes no points table" test ! -e "$T/shard1/sweep_points.csv"
expect_exit 0 "$TROTLAB" sweep merge --out "$T/merged" "$T/shard3" "$T/shard1" "$T/shard2"
check "3 shards merged equal the unsharded sweep byte for byte" same_results "$T/ref" "$T/merged"
check "the merged folder has its plots" test -s "$T/merged/sweep_rms_verr.png"
expect_rejected "$T/merged_missing" "$TROTLAB" sweep merge --out "$T/merged_missing" "$T/shard1" "$T/shard2"
check "merge names the missing runs" contains "$LAST_ERR" "missing"
expect_exit 0 "$TROTLAB" sweep --config "$T/spec_changed.yaml" --out "$T/other1" --shard 1/3
expect_rejected "$T/merged_other" "$TROTLAB" sweep merge --out "$T/merged_other" "$T/shard1" "$T/other1"
check "shards of different specs are refused" contains "$LAST_ERR" "another spec"
expect_exit 2 "$TROTLAB" sweep --config "$S" --out "$T/shard1" --shard 2/3 --resume
check "resuming a shard as another shard is refused" contains "$LAST_ERR" "another shard"

# ---- kept runs replay ---------------------------------------------------------------------
cat >"$T/keep.yaml" <<'EOF'
settings:
  rollout: {duration: 0.5, settle: 0.2, ramp: 0.1}
controllers: [C5]
robots: [hyqreal]
parameters:
  zip: [{mpc.samples: [10, 15], mpc.weight_input: [1e-9, 1e-8]}]
EOF
expect_exit 0 "$TROTLAB" sweep --config "$T/keep.yaml" --out "$T/keep" --keep-runs
check "--keep-runs writes each run's rollout" test -s "$T/keep/runs/run1_rollout.csv"
expect_exit 0 "$TROTLAB" rollout --config "$T/keep/runs/run1_settings.yaml" --out "$T/keep_replay"
check "a kept run replays with rollout --config byte for byte" \
  cmp -s "$T/keep/runs/run1_rollout.csv" "$T/keep_replay/rollout.csv"
check "zip: the keys vary together (2 points)" test "$(($(wc -l <"$T/keep/sweep_runs.csv") - 1))" -eq 2
check "a zip sweep (no full grid) is drawn as lines" test -s "$T/keep/sweep_rms_verr.png"
cat >"$T/grid2.yaml" <<'EOF'
settings:
  rollout: {duration: 0.3, settle: 0.1, ramp: 0.1}
controllers: [C5]
robots: [hyq]
parameters:
  grid: {mpc.weight_orientation: [1, 10], mpc.weight_input: [1e-9, 1e-7]}
EOF
expect_exit 0 "$TROTLAB" sweep --config "$T/grid2.yaml" --out "$T/grid2"
check "a 2-D grid is drawn as heatmaps" test -s "$T/grid2/sweep_rms_verr.png"
check "no plot failed" test "$(grep -c note "$LAST_ERR")" -eq 0

# ---- sampled points ---------------------------------------------------------------------------
cat >"$T/lhs.yaml" <<'EOF'
settings:
  rollout: {duration: 0.3, settle: 0.1, ramp: 0.1}
controllers: [C1]
robots: [hyq]
parameters:
  lhs: {count: 4, seed: 3, ranges: {trunk.kp_z: {min: 500, max: 8000, scale: log}}}
EOF
expect_exit 0 "$TROTLAB" sweep --config "$T/lhs.yaml" --out "$T/lhs"
check "lhs: 4 points" test "$(($(wc -l <"$T/lhs/sweep_runs.csv") - 1))" -eq 4

# ---- bad input --------------------------------------------------------------------------------
bad() {  # bad NAME 'spec text' [flags...]: refused with exit 2 and nothing written
  local name=$1 text=$2
  shift 2
  printf '%b' "$text" >"$T/bad_$name.yaml"
  expect_rejected "$T/bad_$name" "$TROTLAB" sweep --config "$T/bad_$name.yaml" --out "$T/bad_$name" "$@"
}
bad unknown_top 'parameterz: {}\n'
bad unknown_key 'parameters:\n  grid: {mpc.sampels: [10]}\n'
bad out_of_range 'parameters:\n  grid: {mpc.samples: [0, 10]}\n'
bad not_number 'parameters:\n  grid: {mpc.samples: [ten]}\n'
bad map_value 'parameters:\n  grid: {mpc.samples: {a: 1}}\n'
bad scalar_grid 'parameters:\n  grid: {mpc.samples: 10}\n'
bad zip_lengths 'parameters:\n  zip: [{mpc.samples: [10, 20], mpc.rate: [25]}]\n'
bad log_zero 'parameters:\n  random: {count: 3, ranges: {mpc.weight_input: {min: 0, max: 1, scale: log}}}\n'
bad min_max 'parameters:\n  random: {count: 3, ranges: {mpc.weight_input: {min: 1, max: 0.1}}}\n'
bad sample_choice 'parameters:\n  lhs: {count: 3, ranges: {mpc.formulation: {min: 0, max: 1}}}\n'
bad two_samplers 'parameters:\n  random: {count: 2, ranges: {mpc.rate: {min: 25, max: 50}}}\n  lhs: {count: 2, ranges: {mpc.rate: {min: 25, max: 50}}}\n'
bad robot_param 'parameters:\n  grid: {robot: [hyq]}\n'
bad study_key 'parameters:\n  grid: {study.trials: [1, 2]}\n'
bad swept_and_set 'scenarios:\n  - {name: a, set: {mpc.samples: 10}}\nparameters:\n  grid: {mpc.samples: [10, 20]}\n'
bad scenario_name 'scenarios:\n  - {name: "a b"}\n'
bad scenario_twice 'scenarios:\n  - {name: a}\n  - {name: a}\n'
bad seeds_twice 'seeds: [1, 1]\n'
bad seeds_and_trials 'seeds: [1]\ntrials: 2\n'
bad controller 'controllers: [C9]\n'
bad robot_missing 'robots: [nosuchrobot]\n'
bad settings_key 'settings:\n  mpc: {samples: 500}\n'
bad settings_section 'settings:\n  study: {trials: 2}\n'
bad duplicate_key 'seeds: [1]\nseeds: [2]\n'
bad two_docs 'seeds: [1]\n---\nseeds: [2]\n'
bad not_a_map '[1, 2]\n'
bad plot_metric 'plot: {metrics: [rms_nothing]}\n'
bad too_many 'parameters:\n  grid: {mpc.samples: [5,6,7,8,9,10,11,12,13,14], mpc.rate: [1,2,5,10,25,50,125,250,500,1000], gait.step_frequency: [1,1.1,1.2,1.3,1.4,1.5,1.6,1.7,1.8,1.9], legs.stance_kp: [1,2,3,4,5,6,7,8,9,10], legs.stance_kd: [1,2,3,4,5,6,7,8,9,10,11]}\n'
bad empty_grid 'parameters:\n  grid: {mpc.samples: []}\n'
printf 'seeds: [1]\n' >"$T/ok.yaml"
for s in 0/2 3/2 x 1/0 2; do
  expect_rejected "$T/bad_shard" "$TROTLAB" sweep --config "$T/ok.yaml" --out "$T/bad_shard" --shard "$s"
done
expect_rejected "$T/bad_jobs" "$TROTLAB" sweep --config "$T/ok.yaml" --out "$T/bad_jobs" --jobs 0
expect_rejected "$T/bad_noconfig" "$TROTLAB" sweep --out "$T/bad_noconfig"
expect_rejected "$T/bad_nofile" "$TROTLAB" sweep --config "$T/nosuch.yaml" --out "$T/bad_nofile"
mkdir -p "$T/dir_journal/sweep_journal.csv"
expect_exit 2 "$TROTLAB" sweep --config "$T/ok.yaml" --out "$T/dir_journal" --resume
check "a journal that is a directory is refused" contains "$LAST_ERR" "sweep_journal.csv"

# ---- --set --------------------------------------------------------------------------------
expect_exit 0 "$TROTLAB" sweep --config "$T/lhs.yaml" --out "$T/lhs_set" --set rollout.duration=0.2
check "--set changes the base settings (recorded in settings.yaml)" contains "$T/lhs_set/settings.yaml" "duration: 0.2 "
expect_rejected "$T/set_swept" "$TROTLAB" sweep --config "$S" --out "$T/set_swept" --set gait.step_frequency=1.5
check "--set of a swept key names the conflict" contains "$LAST_ERR" "swept"
expect_rejected "$T/set_bad" "$TROTLAB" sweep --config "$S" --out "$T/set_bad" --set mpc.samples=0
expect_rejected "$T/set_unknown" "$TROTLAB" sweep --config "$S" --out "$T/set_unknown" --set mpc.nothing=1
expect_rejected "$T/set_study" "$TROTLAB" sweep --config "$S" --out "$T/set_study" --set study.trials=2
expect_rejected "$T/set_log" "$TROTLAB" sweep --config "$S" --out "$T/set_log" --set rollout.log_mpc=true
check "rollout.log_mpc without --keep-runs names the flag" contains "$LAST_ERR" "keep-runs"
expect_rejected "$T/set_robot" "$TROTLAB" sweep --config "$S" --out "$T/set_robot" --set robot=hyqreal
check "--set robot with a robots list is refused (no silent override)" contains "$LAST_ERR" "robots"

# ---- mpc.latency ------------------------------------------------------------------------------
expect_exit 0 "$TROTLAB" rollout --controller C5 --duration 0.3 --set mpc.latency=measured --out "$T/lat"
check "measured latency: settings.yaml says the run is not reproducible" contains "$T/lat/settings.yaml" "reproducible: false"
expect_exit 0 "$TROTLAB" rollout --controller C5 --duration 0.3 --set mpc.latency=0.01 --out "$T/lat_fixed"
check "fixed latency: reproducible" contains "$T/lat_fixed/settings.yaml" "reproducible: true"
expect_rejected "$T/lat_bad" "$TROTLAB" rollout --set mpc.latency=soon --out "$T/lat_bad"
check "a bad latency names what is allowed" contains "$LAST_ERR" "measured"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
