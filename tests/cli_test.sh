#!/usr/bin/env bash
# End-to-end checks of the trotlab command line: smoke runs of every subcommand, byte-level
# determinism of the outputs, and bad input (exit 2, one "trotlab: error:" line on stderr,
# nothing written).
#
# usage: cli_test.sh TROTLAB_BINARY SCRATCH_DIR MODELS_DIR
set -u

TROTLAB=${1:?usage: cli_test.sh TROTLAB_BINARY SCRATCH_DIR MODELS_DIR}
SCRATCH=${2:?scratch dir}
MODELS=${3:?models dir}

rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$SCRATCH

# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

# ------------------------------------------------------------------------------------------
# Smoke: help, and each subcommand's outputs.
expect_exit 0 "$TROTLAB" --help
for sub in dynamics gait leg-inertia rollout; do
  expect_exit 0 "$TROTLAB" "$sub" --help
  check "$sub --help prints usage" contains "$LAST_OUT" "Usage"
done

if expect_exit 0 "$TROTLAB" dynamics --robot hyq; then
  for key in '"M"' '"h"' '"J_feet"' '"foot_positions"' '"joint_names"'; do
    check "dynamics JSON has $key" contains "$LAST_OUT" "$key"
  done
  check "dynamics without --qdd has no w_l" bash -c "! grep -q '\"w_l\"' '$LAST_OUT'"
  if command -v python3 >/dev/null; then
    check "dynamics prints valid JSON with an 18x18 M" python3 -c "
import json, sys
d = json.load(open('$LAST_OUT'))
M = d['M']
sys.exit(0 if len(M) == 18 and all(len(r) == 18 for r in M) and len(d['joint_names']) == 12 else 1)"
  fi
fi
if expect_exit 0 "$TROTLAB" dynamics --robot hyq --qdd 1,2,3,4,5,6,7,8,9,10,11,12; then
  check "dynamics --qdd adds w_l" contains "$LAST_OUT" '"w_l"'
fi
expect_exit 0 "$TROTLAB" dynamics --robot hyqreal --out "$T/dyn.json"
check "dynamics --out writes the file" test -s "$T/dyn.json"

D=$T/gait
expect_exit 0 "$TROTLAB" gait --fs 1.4 --df 0.65 --cycles 2 --out "$D"
check "gait writes gait_events.csv" test -s "$D/gait_events.csv"
check "gait writes stance_changes.csv" test -s "$D/stance_changes.csv"
check "gait prints the tables" contains "$LAST_OUT" "Stance changes"

HAVE_GNUPLOT=0
command -v gnuplot >/dev/null && HAVE_GNUPLOT=1

D=$T/li1
expect_exit 0 "$TROTLAB" leg-inertia --robot hyq --cycles 1 --out "$D"
check "leg-inertia writes leg_inertia_hyq.csv" test -s "$D/leg_inertia_hyq.csv"
check "leg-inertia writes leg_inertia_summary.csv" test -s "$D/leg_inertia_summary.csv"
if [ $HAVE_GNUPLOT -eq 1 ]; then
  check "leg-inertia writes leg_inertia.png (gnuplot present)" test -s "$D/leg_inertia.png"
fi

D=$T/ro1
expect_exit 0 "$TROTLAB" rollout --robot hyqreal --duration 1 --out "$D"
for f in rollout.csv touchdowns.csv summary.yaml; do
  check "rollout writes $f" test -s "$D/$f"
done
check "rollout summary says ok" contains "$D/summary.yaml" "status: ok"
if [ $HAVE_GNUPLOT -eq 1 ]; then
  check "rollout writes rollout.png (gnuplot present)" test -s "$D/rollout.png"
fi

# ------------------------------------------------------------------------------------------
# Determinism: the same command twice gives byte-identical files.
D2=$T/ro2
expect_exit 0 "$TROTLAB" rollout --robot hyqreal --duration 1 --out "$D2"
for f in rollout.csv touchdowns.csv; do
  check "rollout $f identical across runs" cmp -s "$T/ro1/$f" "$D2/$f"
done
expect_exit 0 "$TROTLAB" leg-inertia --robot hyq --cycles 1 --out "$T/li2"
for f in leg_inertia_hyq.csv leg_inertia_summary.csv; do
  check "leg-inertia $f identical across runs" cmp -s "$T/li1/$f" "$T/li2/$f"
done

# ------------------------------------------------------------------------------------------
# Bad input: exit 2, one error line, no output created.
N=$T/no_out  # must never appear

# Robots: unknown name, missing file, malformed URDF, three legs.
echo '<robot name="broken"><link name="trunk">' >"$T/broken.urdf"
if [ -f "$MODELS/hyq.urdf" ]; then
  # Drop the RH leg: everything from its comment up to (not including) </robot>.
  sed '/<!-- RH leg -->/,/<\/robot>/{/<\/robot>/!d;}' "$MODELS/hyq.urdf" >"$T/three_legs.urdf"
  check "three-leg URDF has no RH links" bash -c "! grep -q 'rh_' '$T/three_legs.urdf'"
  check "three-leg URDF still has LH links" contains "$T/three_legs.urdf" "lh_foot"
else
  fail "models dir $MODELS has no hyq.urdf"
fi
for robot in nosuchrobot "$T/does_not_exist.urdf" "$T/broken.urdf" "$T/three_legs.urdf"; do
  expect_rejected "$N" "$TROTLAB" dynamics --robot "$robot" --out "$N"
  expect_rejected "$N" "$TROTLAB" leg-inertia --robot "$robot" --cycles 1 --out "$N"
  expect_rejected "$N" "$TROTLAB" rollout --robot "$robot" --duration 1 --out "$N"
done

# Gait timing values.
for bad in "--fs 0" "--fs -1" "--df 0" "--df 1" "--df 1.5" "--fs abc" "--cycles 0"; do
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" gait $bad --out "$N"
done
for bad in "--fs 0" "--fs -1" "--df 0" "--df 1" "--df 1.5"; do
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" leg-inertia --robot hyq $bad --out "$N"
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" rollout --duration 1 $bad --out "$N"
done

# dynamics state vectors.
Q11=0,0.7,-1.4,0,0.7,-1.4,0,-0.7,1.4,0,-0.7
U17=0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0
expect_rejected "$N" "$TROTLAB" dynamics --robot hyq --q "$Q11" --out "$N"
expect_rejected "$N" "$TROTLAB" dynamics --robot hyq --u "$U17" --out "$N"
expect_rejected "$N" "$TROTLAB" dynamics --robot hyq --q "0,0.7,-1.4,0,0.7,-1.4,0,-0.7,1.4,0,-0.7,x" \
  --out "$N"
expect_rejected "$N" "$TROTLAB" dynamics --robot hyq --base-quat 1,1,0,0 --out "$N"
expect_rejected "$N" "$TROTLAB" dynamics --robot hyq --qdd 1,2,3 --out "$N"

# rollout options.
# (C5, the MPC configuration, was rejected with exit 2 while the MPC was not built; it is
# accepted now, so its checks are on the MPC options instead.)
for bad in "--controller C9" "--controller C5 --mpc-samples 0" "--mpc-formulation nosuch" \
  "--rate 0" "--dt 0" "--push 700@20+0.1" "--push 700" "--vf 99" \
  "--controller C8 --set wbc.weight_acceleration=0" "--set wbc.weight_swing=-1" \
  "--controller C5 --set mpc.delay_compensation=2" "--controller C5 --set mpc.latency=fast"; do
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" rollout --duration 1 $bad --out "$N"
done
for bad in -1 0; do
  expect_rejected "$N" "$TROTLAB" rollout --duration "$bad" --out "$N"
done

# Config files.
printf 'robot: hyqreal\nbogus_key: 1\n' >"$T/unknown_key.yaml"
printf 'rollout:\n  duration: -3\n' >"$T/out_of_range.yaml"
printf 'rollout:\n  durration: 3\n' >"$T/unknown_field.yaml"
printf 'rollout: {duration: [1, 2\n' >"$T/not_yaml.yaml"
printf 'just a string\n' >"$T/scalar.yaml"
for cfg in unknown_key out_of_range unknown_field not_yaml scalar; do
  expect_rejected "$N" "$TROTLAB" rollout --config "$T/$cfg.yaml" --duration 1 --out "$N"
done
expect_rejected "$N" "$TROTLAB" rollout --config "$T/missing.yaml" --duration 1 --out "$N"
printf 'leg_inertia:\n  cycles: 0\n' >"$T/li_bad.yaml"
expect_rejected "$N" "$TROTLAB" leg-inertia --robot hyq --config "$T/li_bad.yaml" --out "$N"
expect_rejected "$N" "$TROTLAB" leg-inertia --robot hyq --config "$T/missing.yaml" --out "$N"
expect_rejected "$N" "$TROTLAB" leg-inertia --robot hyq --config "$T/not_yaml.yaml" --out "$N"

# A good config file is accepted (control for the rejections above).
printf 'robot: hyqreal\ncontroller: C1\nrollout:\n  duration: 0.5\ncommand:\n  vf: 0.3\n' >"$T/good.yaml"
expect_exit 0 "$TROTLAB" rollout --config "$T/good.yaml" --out "$T/ro_cfg"
check "rollout from a config writes summary.yaml" test -s "$T/ro_cfg/summary.yaml"

# ------------------------------------------------------------------------------------------
# Foothold evaluation, margin study and heightmap datasets.
python3 -c "print('\n'.join(','.join(['0']*15) for _ in range(15)))" >"$T/hm15.csv" 2>/dev/null ||
  for i in $(seq 15); do echo "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0"; done >"$T/hm15.csv"
head -n 14 "$T/hm15.csv" >"$T/hm14.csv"
sed '3s/^0,/nan,/' "$T/hm15.csv" >"$T/hm_nan.csv"
D=$T/fh
if expect_exit 0 "$TROTLAB" footholds --heightmap "$T/hm15.csv" --out "$D"; then
  check "footholds writes footholds.csv (226 lines)" test "$(wc -l <"$D/footholds.csv")" -eq 226
  check "footholds prints the optimal cell" contains "$LAST_OUT" "optimal cell (7, 7)"
fi
if [ $HAVE_GNUPLOT -eq 1 ]; then
  check "footholds writes footholds.png (gnuplot present)" test -s "$D/footholds.png"
fi
for bad in "--margin 8" "--margin -1" "--leg XX" "--robot nosuchrobot" "--step-height 2"; do
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" footholds --heightmap "$T/hm15.csv" $bad --out "$N"
done
expect_rejected "$N" "$TROTLAB" footholds --heightmap "$T/hm14.csv" --out "$N"
expect_rejected "$N" "$TROTLAB" footholds --heightmap "$T/hm_nan.csv" --out "$N"
expect_rejected "$N" "$TROTLAB" footholds --heightmap "$T/missing.csv" --out "$N"
expect_rejected "$N" "$TROTLAB" footholds --out "$N"
expect_rejected "$N" "$TROTLAB" footholds --scenario "$T/missing.yaml" --at 0,0 --out "$N"
expect_exit 0 "$TROTLAB" heightmaps generate --n 20 --seed 3 --out "$T/hmA"
expect_exit 0 "$TROTLAB" heightmaps generate --n 20 --seed 3 --out "$T/hmB"
check "heightmaps generate is deterministic per seed" cmp -s "$T/hmA/heightmaps.csv" "$T/hmB/heightmaps.csv"
check "heightmaps.csv has 21 lines" test "$(wc -l <"$T/hmA/heightmaps.csv")" -eq 21
check "heightmaps generate records its settings (dataset.seed)" contains "$T/hmA/settings.yaml" "seed: 3 "
expect_exit 0 "$TROTLAB" heightmaps generate --config "$T/hmA/settings.yaml" --out "$T/hmC"
check "heightmaps generate replays from its settings.yaml" cmp -s "$T/hmA/heightmaps.csv" "$T/hmC/heightmaps.csv"
check "footholds records its settings (query.heightmap)" contains "$D/settings.yaml" "heightmap: "
expect_exit 0 "$TROTLAB" footholds --config "$D/settings.yaml" --out "$T/fh_replay"
check "footholds replays from its settings.yaml" cmp -s "$D/footholds.csv" "$T/fh_replay/footholds.csv"
expect_exit 0 "$TROTLAB" footholds --heightmap "$T/hm15.csv" --early-outs --out "$T/fh_early"
check "--early-outs is footholds.all_reasons = 0" contains "$T/fh_early/settings.yaml" "all_reasons: 0"
expect_rejected "$N" "$TROTLAB" footholds --heightmap "$T/hm15.csv" --ground high --out "$N"
check "a bad --ground names what is allowed" contains "$LAST_ERR" "terrain"
expect_exit 0 "$TROTLAB" dynamics --robot hyq --set state.q=0,0.7,-1.4,0,0.7,-1.4,0,-0.7,1.4,0,-0.7,1.4 --out "$T/dyn_set.json"
check "dynamics takes the state as keys (--set state.q)" test -s "$T/dyn_set.json"
for bad in "--n 0" "--noise -1" "--margin 8" "--leg XX"; do
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" heightmaps generate $bad --out "$N"
done
if expect_exit 0 "$TROTLAB" study margin --maps 20 --max-margin 4 --out "$T/mg"; then
  check "study margin writes margin.csv" test -s "$T/mg/margin.csv"
fi
printf 'leg,error_apex[m]\nLF,0.03\n' >"$T/td.csv"
printf 'leg,error_apex[m]\nLF,abc\n' >"$T/td_bad.csv"
expect_exit 0 "$TROTLAB" study margin --maps 10 --touchdowns "$T/td.csv" --out "$T/mg2"
check "study margin with touchdowns writes margin_errors.csv" test -s "$T/mg2/margin_errors.csv"
for bad in "--max-margin 8" "--maps 0" "--quantile 2" "--touchdowns $T/missing.csv" \
  "--touchdowns $T/td_bad.csv" "--leg RH --touchdowns $T/td.csv" "--scenario $T/missing.yaml"; do
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" study margin --maps 10 $bad --out "$N"
done

# Terrain study: a short run, and its config's footholds section checked like the others.
BEAMS=$MODELS/../examples/scenario_beams.yaml
if expect_exit 0 "$TROTLAB" study terrain --robot hyqreal --controllers C1 --trials 1 \
  --duration 1 --scenario "$BEAMS" --out "$T/terr"; then
  check "study terrain writes terrain_summary.csv" test -s "$T/terr/terrain_summary.csv"
  check "terrain_summary.csv has the crossed column" grep -q "crossed\[-\]" "$T/terr/terrain_summary.csv"
fi
printf 'footholds:\n  margin: 8\n' >"$T/terr_bad_margin.yaml"
printf 'footholds:\n  margn: 2\n' >"$T/terr_bad_key.yaml"
printf 'rollout:\n  line_gain: -1\n' >"$T/terr_bad_gain.yaml"
printf 'swing_reach:\n  reach_samples: -1\n' >"$T/terr_bad_reach.yaml"
printf 'rollout:\n  finish_x: -2\n' >"$T/terr_bad_finish.yaml"
printf 'trunk:\n  workspace_load: 5\n' >"$T/terr_bad_load.yaml"
printf 'mpc:\n  reference_smoothing: -0.1\n' >"$T/terr_bad_smooth.yaml"
for cfg in terr_bad_margin terr_bad_key terr_bad_gain terr_bad_reach terr_bad_finish \
  terr_bad_load terr_bad_smooth; do
  expect_rejected "$N" "$TROTLAB" study terrain --robot hyqreal --controllers C1 --trials 1 \
    --duration 1 --scenario "$BEAMS" --config "$T/$cfg.yaml" --out "$N"
done

# ------------------------------------------------------------------------------------------
# Outputs onto what is not a regular file: a FIFO and a device are written into (never
# replaced), a symlink is followed (its target replaced, the link kept), a directory where a
# file must go is exit 2 with nothing written, a full device is exit 2.
O=$T/targets
rm -rf "$O"
mkdir -p "$O"
mkfifo "$O/pipe"
cat "$O/pipe" >"$O/from_pipe.json" &
reader=$!
expect_exit 0 "$TROTLAB" dynamics --robot hyq --out "$O/pipe"
wait "$reader"
check "dynamics --out FIFO: the JSON came through the pipe" contains "$O/from_pipe.json" '"M"'
check "dynamics --out FIFO: still a FIFO" test -p "$O/pipe"
echo old >"$O/target.json"
ln -s target.json "$O/link.json"
expect_exit 0 "$TROTLAB" dynamics --robot hyq --out "$O/link.json"
check "dynamics --out symlink: link kept" test -L "$O/link.json"
check "dynamics --out symlink: target replaced" contains "$O/target.json" '"M"'
if mknod "$O/null" c 1 3 2>/dev/null; then
  expect_exit 0 "$TROTLAB" dynamics --robot hyq --out "$O/null"
  check "dynamics --out device node: still a character device" test -c "$O/null"
fi
expect_exit 0 "$TROTLAB" dynamics --robot hyq --out /dev/null
check "dynamics --out /dev/null: still a character device" test -c /dev/null
mkdir -p "$O/dir.json"
expect_exit 2 "$TROTLAB" dynamics --robot hyq --out "$O/dir.json"
check "dynamics --out directory: names the directory" contains "$LAST_ERR" "is a directory"
if [ -e /dev/full ]; then
  expect_exit 2 "$TROTLAB" dynamics --robot hyq --out /dev/full
  check "dynamics --out /dev/full: says no space" contains "$LAST_ERR" "No space left"
fi
# A directory in the place of one of rollout's files: exit 2 before anything is written.
rm -rf "$O/ro"
mkdir -p "$O/ro/rollout.png"
expect_exit 2 "$TROTLAB" rollout --robot hyq --duration 0.2 --out "$O/ro"
check "rollout with rollout.png a directory writes nothing" \
  test "$(ls "$O/ro")" = "rollout.png"
check "no temporary file left in $O" test -z "$(find "$O" -name '*.tmp.*')"

# Inputs that are not regular files are refused at once (no unbounded read, no blocking).
mkfifo "$O/robot_pipe"
expect_exit 2 timeout 20 "$TROTLAB" dynamics --robot /dev/zero
check "--robot /dev/zero: not a regular file" contains "$LAST_ERR" "not a regular file"
expect_exit 2 timeout 20 "$TROTLAB" dynamics --robot "$O/robot_pipe"
expect_exit 2 timeout 20 "$TROTLAB" rollout --config "$O/robot_pipe" --out "$O/none"
check "no temporary file left in $O" test -z "$(find "$O" -name '*.tmp.*')"

# ------------------------------------------------------------------------------------------
# Hostile inputs: each caught where it enters, one error line, exit 2, nothing written.
H=$T/hostile
rm -rf "$H"
mkdir -p "$H"
N=$H/none
printf 'controllers: []\n' >"$H/ctl_empty.yaml"
printf 'controllers: C1\n' >"$H/ctl_scalar.yaml"
printf 'robot: [hyq, hyqreal]\n' >"$H/robot_list.yaml"
printf 'controller: [C1]\n' >"$H/controller_list.yaml"
printf 'pushes: [{force: 700}]\n' >"$H/pushes_map.yaml"
printf 'study:\n  trials: 1.5\n' >"$H/trials_frac.yaml"
printf 'study:\n  seed: abc\n' >"$H/seed_text.yaml"
printf 'mpc:\n  rate: 25\n  rate: 50\n' >"$H/dup_key.yaml"
printf 'rollout:\n  duration: 1\n---\nrollout:\n  duration: 2\n' >"$H/two_docs.yaml"
printf ',\n' >"$H/stray_comma.yaml"
printf 'rollout:\n  duration: [1, 2]\n' >"$H/list_for_scalar.yaml"
printf 'rollout: 3\n' >"$H/scalar_for_map.yaml"
for cfg in ctl_empty ctl_scalar; do
  expect_rejected "$N" "$TROTLAB" study push --config "$H/$cfg.yaml" --duration 0.5 --out "$N"
  check "study push $cfg: names controllers" contains "$LAST_ERR" "controllers"
done
for cfg in robot_list controller_list pushes_map dup_key two_docs stray_comma list_for_scalar \
  scalar_for_map; do
  expect_rejected "$N" timeout 60 "$TROTLAB" rollout --config "$H/$cfg.yaml" --duration 0.2 --out "$N"
done
for cfg in trials_frac seed_text; do
  expect_rejected "$N" "$TROTLAB" study terrain --config "$H/$cfg.yaml" --duration 0.2 --out "$N"
done
expect_exit 2 "$TROTLAB" frobnicate
check "unknown command named" contains "$LAST_ERR" "unknown command"
expect_exit 2 "$TROTLAB" study frobnicate
expect_rejected "$N" "$TROTLAB" rollout --mpc-samples 2147483647 --out "$N"
check "huge integer: outside the range, not 'not an integer'" contains "$LAST_ERR" "outside"
expect_rejected "$N" timeout 60 "$TROTLAB" rollout --controller C5 --mpc-samples 1000 --duration 2 --out "$N"
expect_exit 2 "$TROTLAB" dynamics --robot hyq --qdd 1e308,1e308,1e308,1,1,1,1,1,1,1,1,1
expect_exit 2 "$TROTLAB" dynamics --robot hyq --u 1e200,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0
expect_rejected "$N" "$TROTLAB" rollout --push 1e50@1+0.1 --duration 1 --out "$N"
expect_rejected "$N" "$TROTLAB" study margin --scenario "$BEAMS" --path 0,0,1e9,0 --out "$N"
printf 'margin:\n  path_step: 1e-9\n' >"$H/path_step.yaml"
expect_rejected "$N" timeout 60 "$TROTLAB" study margin --config "$H/path_step.yaml" \
  --scenario "$BEAMS" --path 0,0,4,0 --out "$N"
printf 'footholds:\n  cells: 14\n' >"$H/even_cells.yaml"
expect_rejected "$N" "$TROTLAB" study margin --config "$H/even_cells.yaml" --out "$N"
check "even cells blamed on footholds.cells" contains "$LAST_ERR" "footholds.cells = 14"
printf 'extent: [0, -1, 4, 1]\nobstacles:\n  - {type: step, x: 1, height: 1e308}\n' >"$H/huge_step.yaml"
expect_rejected "$N" "$TROTLAB" rollout --scenario "$H/huge_step.yaml" --duration 0.2 --out "$N"
# URDFs: huge and non-numeric masses, NaN origin, missing limit, duplicate joint, massless
# leg links, 100 000 nested elements.
HYQ=$MODELS/hyq.urdf
sed '0,/<mass value="[^"]*"/s//<mass value="1e30"/' "$HYQ" >"$H/heavy.urdf"
sed '0,/<mass value="[^"]*"/s//<mass value="abc"/' "$HYQ" >"$H/mass_text.urdf"
sed '0,/<origin xyz="[^"]*"/s//<origin xyz="nan 0 0"/' "$HYQ" >"$H/nan_origin.urdf"
sed '0,/<limit [^>]*\/>/s///' "$HYQ" >"$H/no_limit.urdf"
sed 's/name="lf_kfe_joint"/name="lf_hfe_joint"/' "$HYQ" >"$H/dup_joint.urdf"
awk '/<link name="lf_lowerleg"/{f=1} f&&/<mass value=/{sub(/value="[^"]*"/,"value=\"0\"");f=0} {print}' \
  "$HYQ" >"$H/massless.urdf"
python3 -c "print('<robot name=\"d\">' + '<a>' * 100000 + '</robot>')" >"$H/deep.urdf"
for u in heavy mass_text nan_origin no_limit dup_joint massless deep; do
  expect_exit 2 timeout 60 "$TROTLAB" dynamics --robot "$H/$u.urdf"
done
check "100 000 nested URDF elements: refused before parsing" contains "$LAST_ERR" "nest deeper"
expect_exit 2 "$TROTLAB" dynamics --robot "$H/mass_text.urdf"
check "non-numeric mass: says not a number" contains "$LAST_ERR" "'abc' is not a number"
expect_exit 2 "$TROTLAB" dynamics --robot "$H/no_limit.urdf"
check "missing limit: the parser's reason" contains "$LAST_ERR" "does not specify limits"
expect_exit 2 "$TROTLAB" dynamics --robot "$H/massless.urdf"
check "massless leg link named" contains "$LAST_ERR" "lf_lowerleg"
# A full filesystem: exit 2, nothing left (not even the folder the run made).
mkdir -p "$H/small"
if mount -t tmpfs -o size=64k tmpfs "$H/small" 2>/dev/null; then
  expect_exit 2 "$TROTLAB" rollout --robot hyq --duration 1 --out "$H/small/ro"
  check "full tmpfs: says no space" contains "$LAST_ERR" "No space left"
  check "full tmpfs: nothing left" test -z "$(ls -A "$H/small")"
  umount "$H/small"
fi
# A blow-up is "diverged", not "fell".
expect_exit 0 "$TROTLAB" rollout --robot hyq --push 100000@1+0.1 --duration 1.5 --out "$H/dv"
check "a 100 kN push: status diverged" contains "$H/dv/summary.yaml" "status: diverged"
# A valid run prints nothing on stderr (no gnuplot warnings for a flat map).
python3 -c "print('\n'.join(','.join(['0']*15) for _ in range(15)))" >"$H/flat.csv"
expect_exit 0 "$TROTLAB" footholds --heightmap "$H/flat.csv" --out "$H/fh"
check "footholds on a flat map: stderr empty" test ! -s "$LAST_ERR"
# margin_errors.csv: no NaN when the required margin exceeds the map.
printf 'leg,error_apex[m]\nLF,0.5\n' >"$H/big_errors.csv"
expect_exit 0 "$TROTLAB" study margin --maps 5 --touchdowns "$H/big_errors.csv" --out "$H/mg"
check "margin_errors.csv has no nan" test -z "$(grep -i nan "$H/mg/margin_errors.csv")"

# More hostile values found by a sweep: each exit 2 with one line naming the flag or key.
expect_exit 2 "$TROTLAB" gait --fs 1e-320
check "--fs 1e-320 named with its range" contains "$LAST_ERR" "--fs gait.step_frequency = .* outside the allowed range \[0.1, 10\]"
expect_rejected "$N" "$TROTLAB" leg-inertia --robot hyq --fs 1e-6 --cycles 1 --out "$N"
expect_exit 2 "$TROTLAB" gait --df 0.9999999999999999
expect_exit 2 "$TROTLAB" gait --cycles 2147483648
check "--cycles names its documented range" contains "$LAST_ERR" "\[1, 1000\]"
expect_rejected "$N" "$TROTLAB" heightmaps generate --n 99999999999 --out "$N"
expect_exit 0 "$TROTLAB" heightmaps generate --seed 2147483647 --n 2 --out "$H/hm_seed"
python3 -c "print('\n'.join(','.join(['0']*15) for _ in range(15)).replace('0','1e308',1))" >"$H/tall.csv"
expect_exit 2 "$TROTLAB" footholds --heightmap "$H/tall.csv"
expect_exit 2 "$TROTLAB" footholds --scenario "$BEAMS" --at 1e308,0
expect_exit 2 "$TROTLAB" footholds --scenario "$BEAMS" --at 1,0 --ground 1e308
sed '0,/<origin xyz="[^"]*"/s//<origin xyz="1e308 0 0"/' "$HYQ" >"$H/far_origin.urdf"
sed '0,/radius="[^"]*"/s//radius="1e308"/' "$HYQ" >"$H/huge_foot.urdf"
sed '0,/<axis xyz="[^"]*"/s//<axis xyz="0 0 1e308"/' "$HYQ" >"$H/huge_axis.urdf"
for u in far_origin huge_foot huge_axis; do
  expect_exit 2 "$TROTLAB" dynamics --robot "$H/$u.urdf"
done
cp "$HYQ" "$H/sidecar.urdf"
printf 'nominal_joint_angles:\n  LF: [-0.2, 0.75, -1.5]\n  RF: [-0.2, 0.75, -1.5]\n  LH: [-0.2, -0.75, 1.5]\n  RH: [-0.2, -0.75, 1.5]\nbogus: 1\n' >"$H/sidecar.yaml"
expect_exit 2 "$TROTLAB" dynamics --robot "$H/sidecar.urdf"
check "sidecar: unknown key named" contains "$LAST_ERR" "bogus"
printf 'robot: hyq\0\nleg_inertia: {vf: 1}\n' >"$H/nul.yaml"
expect_rejected "$N" "$TROTLAB" leg-inertia --config "$H/nul.yaml" --out "$N"
expect_rejected "$N" "$TROTLAB" rollout --robot hyq --duration 0.2 --push '700@0.2+0.1@world:1e160,0,0' --out "$N"
printf 'leg,error_apex[m]\nLF,1e308\n' >"$H/td_huge.csv"
printf 'leg,error_apex[m]\nXX,0.1\n' >"$H/td_leg.csv"
for td in td_huge td_leg; do
  expect_rejected "$N" "$TROTLAB" study margin --maps 3 --touchdowns "$H/$td.csv" --out "$N"
done
printf 'controllers: [C1, C9]\n' >"$H/comp_ctl.yaml"
expect_rejected "$N" "$TROTLAB" study compensation --config "$H/comp_ctl.yaml" --out "$N"
expect_exit 2 "$TROTLAB" gait --out ''
expect_exit 2 "$TROTLAB" dynamics --robot hyq --out ''
expect_exit 2 "$TROTLAB" footholds --heightmap "$H/flat.csv" --out ''
expect_exit 0 "$TROTLAB" rollout --robot hyq --duration 0.2 --rate 333 --out "$H/rate333"
expect_rejected "$N" "$TROTLAB" rollout --robot hyq --controller C5 --duration 0.2 --rate 333 --out "$N"
expect_rejected "$N" "$TROTLAB" rollout --robot hyq --duration 0.2 --hs 0.6 --out "$N"
check "--hs named" contains "$LAST_ERR" "^trotlab: error: --hs"
expect_rejected "$N" "$TROTLAB" study margin --map-drift -0.1 --out "$N"
check "--map-drift named as the flag" contains "$LAST_ERR" "--map-drift"
expect_rejected "$N" "$TROTLAB" rollout --robot hyq --duration 0.2 --switch C9@0.2 --out "$N"
check "the switch named" contains "$LAST_ERR" "switches 'C9@0.2'"
expect_rejected "$N" "$TROTLAB" rollout --robot hyq --duration 0.2 --switch C2@-1 --out "$N"
check "switch time: allowed range named" contains "$LAST_ERR" "outside the rollout \[0,"
expect_rejected "$N" "$TROTLAB" study terrain --controllers C9 --out "$N"
check "controllers named" contains "$LAST_ERR" "controllers: unknown configuration"

# ------------------------------------------------------------------------------------------
# The settings tree: --set on every subcommand, bad keys and values, settings.yaml with
# provenance, and its replay reproducing the run byte for byte (a rollout and one run of
# each study), from any working directory.
S=$T/settings
rm -rf "$S"
mkdir -p "$S"
expect_exit 0 "$TROTLAB" --version
check "--version names the commit" contains "$LAST_OUT" "commit"
expect_exit 0 "$TROTLAB" dynamics --set robot=hyq
expect_exit 0 "$TROTLAB" gait --set gait.duty_factor=0.5
check "gait --set gait.duty_factor applies" contains "$LAST_OUT" "D_f = 0.5"
# Without --fs the step frequency is the robot's scaled default.
expect_exit 0 "$TROTLAB" gait --robot hyq
check "gait --robot hyq: HyQ's scaled step frequency" contains "$LAST_OUT" "f_s = 1.45 Hz"
expect_exit 0 "$TROTLAB" gait
check "gait: HyQReal's step frequency by default" contains "$LAST_OUT" "f_s = 1.4 Hz"
expect_exit 2 "$TROTLAB" gait --robot nosuchrobot
expect_exit 0 "$TROTLAB" leg-inertia --robot hyq --set leg_inertia.cycles=1 --set command.vf=0.3 --out "$S/li"
expect_exit 0 "$TROTLAB" footholds --heightmap "$H/flat.csv" --set footholds.margin=2
expect_exit 0 "$TROTLAB" heightmaps generate --n 3 --set footholds.margin=2 --out "$S/hm"
expect_exit 0 "$TROTLAB" study margin --maps 3 --set margin.max_margin=3 --out "$S/mg"
check "study margin writes settings.yaml" contains "$S/mg/settings.yaml" "max_margin: 3"
for bad in 'mpc.sampels=20' 'mpc.samples=abc' 'mpc.samples=0' 'mpc.samples=[1]' 'gait.sequence=gallop' \
  'mpcsamples' 'leg_inertia.cycles=2' 'command.vf=0.2 --vf 0.3'; do
  # shellcheck disable=SC2086
  expect_rejected "$N" "$TROTLAB" rollout --duration 0.2 --set $bad --out "$N"
done
check "a key given twice is named" contains "$LAST_ERR" "already set by"
expect_rejected "$N" "$TROTLAB" rollout --duration 0.2 --set leg_inertia.cycles=2 --out "$N"
check "a section the command does not take is named" contains "$LAST_ERR" "has no effect on 'trotlab rollout'"
expect_rejected "$N" "$TROTLAB" rollout --duration 0.2 --set mpc.sampels=20 --out "$N"
check "unknown key: the section's keys listed" contains "$LAST_ERR" "keys of mpc: .*mpc.samples"
expect_rejected "$N" "$TROTLAB" rollout --controller C1 --mpc-log --duration 0.2 --out "$N"
check "--mpc-log with C1: no effect" contains "$LAST_ERR" "has no effect"
expect_rejected "$N" "$TROTLAB" rollout --controller C5 --export-qp 99 --duration 0.2 --out "$N"
"$TROTLAB" rollout --controller C1 --mpc-samples 40 --duration 0.2 --out "$S/c1_mpc" >/dev/null 2>"$S/c1_mpc.err"
check "--mpc-samples with C1: one warning line" test "$(grep -c 'warning: --mpc-samples (mpc.samples) has no effect' "$S/c1_mpc.err")" -eq 1
printf 'mpc:\n  samples: 20\nmpc:\n  rate: 25\n' >"$S/dup_section.yaml"
expect_rejected "$N" "$TROTLAB" rollout --config "$S/dup_section.yaml" --duration 0.2 --out "$N"
# settings.yaml: the complete tree and provenance; replayed byte for byte.
expect_exit 0 "$TROTLAB" rollout --robot hyq --controller C5 --vf 0.4 --duration 1 \
  --push 300@1.0+0.1 --out "$S/ro"
for key in 'provenance:' 'git_commit:' 'command_line:' 'sha256:' 'started_utc:' 'finished_utc:' \
  'mpc:' '  weight_orientation: 1' 'controller: C5' 'pushes: \["300@1.0+0.1"\]'; do
  check "settings.yaml holds $key" contains "$S/ro/settings.yaml" "$key"
done
expect_exit 0 "$TROTLAB" rollout --config "$S/ro/settings.yaml" --out "$S/ro_replay"
for f in rollout.csv touchdowns.csv; do
  check "rollout replayed from settings.yaml: $f identical" cmp -s "$S/ro/$f" "$S/ro_replay/$f"
done
expect_exit 0 "$TROTLAB" study compensation --robot hyq --duration 1.5 --segment 0.4 --out "$S/comp"
check "compensation study: C1-C8 separate, C1-C6 in the protocol, the disturbance decomposed" python3 -c "
import csv
rows = list(csv.DictReader(open('$S/comp/compensation_summary.csv')))
sep = [r['configuration'] for r in rows if r['run'] == 'separate']
pro = [r['configuration'] for r in rows if r['run'] == 'protocol']
assert sep == ['C1', 'C2', 'C3', 'C4', 'C5', 'C6', 'C7', 'C8'], sep
assert pro == ['C1', 'C2', 'C3', 'C4', 'C5', 'C6'], pro
for r in rows:
    for q in ('residual', 'e_map', 'e_ic', 'e_plant', 'w_l_a', 'w_l_d'):
        v = float(r['rms_' + q + '_fx[N]'])
        assert v == v and v >= 0, (q, v)
    assert float(r['rms_support_line_moment_w_trunk[N*m]']) >= 0
c2 = [r for r in rows if r['run'] == 'separate' and r['configuration'] == 'C2'][0]
c1 = [r for r in rows if r['run'] == 'separate' and r['configuration'] == 'C1'][0]
assert float(c2['rms_w_ic_fz[N]']) > 0 and float(c1['rms_w_ic_fz[N]']) == 0
"
check "compensation study: the decomposition's figure" test -s "$S/comp/compensation_disturbance.png"
expect_exit 0 "$TROTLAB" study push --robot hyq --duration 7.2 --set study.pushes=1 --out "$S/push"
expect_exit 0 "$TROTLAB" study terrain --robot hyq --controllers C5 --trials 1 --duration 1 --out "$S/terr"
# robot check: the shipped models and a URDF in the published style (dummy root and sensor
# link with placeholder inertias, a continuous knee) load and print YAML; bad models exit 2.
for robot in hyq hyqreal "$MODELS/hyq.urdf"; do
  expect_exit 0 "$TROTLAB" robot check "$robot"
  check "robot check $robot: YAML with four legs and their URDF joint names" python3 -c "
import sys, yaml
d = yaml.safe_load(open('$LAST_OUT'))
legs = d['legs']
assert list(legs) == ['LF', 'RF', 'LH', 'RH'], list(legs)
assert all(len(l['joints']) == 3 and l['foot']['radius'] > 0 for l in legs.values())
assert abs(d['mass'] - sum(l['mass'] for l in legs.values()) - d['trunk']['mass']) < 1e-3"
done
PH='<inertial><mass value="1e-6"/><inertia ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" iyz="1e-6" izz="1e-6"/></inertial>'
sed -e "s|<robot name=\"hyq\">|<robot name=\"hyq_published\"><link name=\"base\">$PH</link><joint name=\"fixed_base\" type=\"fixed\"><parent link=\"base\"/><child link=\"trunk\"/></joint><link name=\"camera\">$PH</link><joint name=\"camera_joint\" type=\"fixed\"><parent link=\"trunk\"/><child link=\"camera\"/><origin xyz=\"0.4 0 0.1\"/></joint>|" \
    -e 's|name="lf_kfe_joint" type="revolute"|name="lf_kfe_joint" type="continuous"|' \
    "$MODELS/hyq.urdf" > "$T/published.urdf"
expect_exit 0 "$TROTLAB" robot check "$T/published.urdf"
check "robot check: a dummy root with a placeholder inertia becomes the trunk link" contains "$LAST_OUT" "link: \"base\""
check "robot check: the folded links are listed" contains "$LAST_OUT" "fixed_links: .\"trunk\", \"camera\"."
expect_rejected "$N" "$TROTLAB" robot check "$T/does_not_exist.urdf"
check "robot check: a missing file is named" contains "$LAST_ERR" "does_not_exist.urdf"
expect_rejected "$N" "$TROTLAB" robot check hyqx
check "robot check: an unknown name lists the shipped robots" contains "$LAST_ERR" "hyqreal"

# Gaits the duty factor cannot support, and plant steps the contact springs cannot take, are
# refused where they enter, naming what is allowed.
expect_rejected "$N" "$TROTLAB" rollout --gait crawl --df 0.6 --duration 0.5 --out "$N"
check "a crawl at D_f 0.6: the smallest duty factor that works is named" contains "$LAST_ERR" "gait.duty_factor >= 0.75"
expect_rejected "$N" "$TROTLAB" rollout --robot hyq --dt 0.0015 --duration 0.5 --out "$N"
check "hyq at a 1.5 ms step: the contact springs' bound is named" contains "$LAST_ERR" "plant.time_step <="

# The model-mismatch study: both plants, side-by-side table, shares, figures; its runs replay;
# --jobs does not change a byte.
expect_exit 0 "$TROTLAB" study mismatch --robot hyq --controllers C1 C6 --duration 1.2 \
  --set study.pushes=1 --set study.push_first=1.0 --out "$S/mis"
for f in mismatch_summary.csv mismatch_share.csv mismatch_bars.png mismatch_hyq.png \
         hyq_C6_pushes_srb_rollout.csv hyq_C1_flat_simbody_rollout.csv settings.yaml; do
  check "study mismatch writes $f" test -s "$S/mis/$f"
done
check "mismatch summary has full, reduced and difference columns" \
  bash -c "head -1 '$S/mis/mismatch_summary.csv' | grep -q 'rms_verr_full\[m/s\],rms_verr_reduced\[m/s\],rms_verr_diff\[m/s\]'"
check "mismatch share has one row per robot, configuration and case" \
  bash -c "[ \$(wc -l < '$S/mis/mismatch_share.csv') -eq 5 ]"
check "mismatch run settings name the reduced plant" \
  contains "$S/mis/hyq_C6_pushes_srb_settings.yaml" "model: srb"
expect_exit 0 "$TROTLAB" study mismatch --robot hyq --controllers C1 C6 --duration 1.2 \
  --set study.pushes=1 --set study.push_first=1.0 --jobs 1 --out "$S/mis1"
for f in mismatch_summary.csv mismatch_share.csv hyq_C6_pushes_srb_rollout.csv; do
  check "study mismatch --jobs 1 and 2: $f identical" cmp -s "$S/mis/$f" "$S/mis1/$f"
done
expect_exit 0 "$TROTLAB" rollout --config "$S/mis/hyq_C6_pushes_srb_settings.yaml" --out "$S/mis_replay"
check "a reduced-plant run replayed by rollout: identical rollout.csv" \
  cmp -s "$S/mis/hyq_C6_pushes_srb_rollout.csv" "$S/mis_replay/rollout.csv"
expect_rejected "$N" "$TROTLAB" rollout --plant rigid --duration 0.5 --out "$N"
check "--plant rigid: names the allowed plants" contains "$LAST_ERR" "simbody"
expect_rejected "$N" "$TROTLAB" rollout --plant srb --set plant.cvode_rel_tol=1e-20 --duration 0.5 --out "$N"
check "a CVODE tolerance beyond double precision is refused" contains "$LAST_ERR" "plant.cvode_rel_tol"
# auto: only keys that scale with the robot take it; settings.yaml records the numbers used.
expect_rejected "$N" "$TROTLAB" rollout --set trunk.kp_z=auto --duration 0.5 --out "$N"
check "auto on a key that does not scale is refused, naming the key" contains "$LAST_ERR" "trunk.kp_z"
expect_exit 0 "$TROTLAB" rollout --robot hyq --set legs.stance_kp=auto --duration 0.5 --out "$S/auto_kp"
check "an auto key is recorded as HyQ's scaled number" contains "$S/auto_kp/settings.yaml" "^  stance_kp: 36.5 "
expect_exit 0 "$TROTLAB" rollout --plant srb --set plant.cvode_max_steps=2 --set plant.cvode_rel_tol=1e-12 --set plant.cvode_abs_tol=1e-14 --duration 0.5 --out "$S/cv_fail"
check "CVODE refusing is diverged with its flag" contains "$S/cv_fail/summary.yaml" "CV_TOO_MUCH_WORK"
check "a diverged reduced-plant run has no NaN" bash -c "! grep -qi nan '$S/cv_fail/rollout.csv'"
for run in comp/hyq_protocol comp/hyq_C2 push/hyq_push_C5 terr/hyq_terrain_C5_0; do
  expect_exit 0 "$TROTLAB" rollout --config "$S/${run}_settings.yaml" --out "$S/replay_${run%%/*}"
  check "study run $run replayed by rollout: identical rollout.csv" \
    cmp -s "$S/${run}_rollout.csv" "$S/replay_${run%%/*}/rollout.csv"
done
check "a study's folder holds its settings.yaml" contains "$S/terr/settings.yaml" "trials: 1"
# From another working directory: the terrain study's default scenario and a config's
# relative paths (examples/study_margin.yaml names scenario_beams.yaml beside it).
TROTLAB_ABS=$(readlink -f "$TROTLAB")
( cd / && "$TROTLAB_ABS" study terrain --robot hyq --controllers C1 --trials 1 --duration 0.3 \
    --out "$(readlink -f "$S")/terr_cwd" >/dev/null 2>"$S/cwd.err" )
check "terrain study from / finds its default scenario" test -s "$S/terr_cwd/terrain_summary.csv"
( cd / && "$TROTLAB_ABS" study margin --config "$(readlink -f "$MODELS/../examples/study_margin.yaml")" --maps 2 \
    --set margin.path_step=1 --out "$(readlink -f "$S")/mg_cwd" >/dev/null 2>>"$S/cwd.err" )
check "margin config from /: scenario relative to the config" test -s "$S/mg_cwd/margin.csv"

# ------------------------------------------------------------------------------------------
# Interruption: SIGINT and SIGKILL at several points of a study and of heightmaps
# generate leave no temporary file after a rerun (SIGINT: none at all), never a summary
# without its per-run files, and the rerun equals an uninterrupted run.
I=$T/interrupt
rm -rf "$I"
mkdir -p "$I"
STUDY=(study compensation --robot hyq --duration 1 --segment 0.5 --jobs 1)
"$TROTLAB" "${STUDY[@]}" --out "$I/ref" >/dev/null 2>&1
check "reference study ran" test -s "$I/ref/compensation_summary.csv"
"$TROTLAB" heightmaps generate --n 3000 --out "$I/hm_ref" >/dev/null 2>&1
check "reference heightmaps ran" test -s "$I/hm_ref/heightmaps.csv"
same_csvs() {  # same_csvs A B: every CSV of A equals B's
  local f ok=0
  for f in "$1"/*.csv; do cmp -s "$f" "$2/$(basename "$f")" || ok=1; done
  [ "$(ls "$1"/*.csv | wc -l)" -eq "$(ls "$2"/*.csv | wc -l)" ] || ok=1
  return $ok
}
for sig in INT KILL; do
  for delay in 0.3 1.2 2.3; do
    D=$I/study_${sig}_$delay
    "$TROTLAB" "${STUDY[@]}" --out "$D" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -s "$sig" "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    if [ "$sig" = INT ]; then
      check "study SIGINT at $delay s: no temporary file" test -z "$(find "$D" -name '*.tmp.*' 2>/dev/null)"
    fi
    if [ -e "$D/compensation_summary.csv" ]; then
      check "study $sig at $delay s: a summary comes with all its files" same_csvs "$I/ref" "$D"
    fi
    "$TROTLAB" "${STUDY[@]}" --out "$D" >/dev/null 2>&1
    check "study rerun after $sig at $delay s: no temporary file" test -z "$(find "$D" -name '*.tmp.*')"
    check "study rerun after $sig at $delay s equals the uninterrupted run" same_csvs "$I/ref" "$D"
    D=$I/hm_${sig}_$delay
    "$TROTLAB" heightmaps generate --n 3000 --out "$D" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -s "$sig" "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    if [ "$sig" = INT ]; then
      check "heightmaps SIGINT at $delay s: no temporary file" test -z "$(find "$D" -name '*.tmp.*' 2>/dev/null)"
    fi
    "$TROTLAB" heightmaps generate --n 3000 --out "$D" >/dev/null 2>&1
    check "heightmaps rerun after $sig at $delay s: no temporary file" test -z "$(find "$D" -name '*.tmp.*')"
    check "heightmaps rerun after $sig at $delay s equals the uninterrupted run" same_csvs "$I/hm_ref" "$D"
  done
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
