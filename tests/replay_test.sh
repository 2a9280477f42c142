#!/usr/bin/env bash
# The 3D replay in a real browser: `rollout --replay`, `trotlab replay` and `study --replay`
# write one self-contained HTML file; headless Chromium loads it with no JavaScript error,
# and two screenshots at different times show the robot moved (the pixels of its region,
# whose screen box the page reports, differ). Bad inputs are refused (exit 2, one line).
#
# usage: replay_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR
set -u

TROTLAB=${1:?usage: replay_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR}
SCRATCH=${2:?scratch dir}
SRC=${3:?source dir}
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$SCRATCH
# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"
DIFF="python3 $SRC/tests/png_region_diff.py"
CHROMIUM=$(command -v chromium || true)
VIEW=880x560  # the page's fixed view size [px] (#size=...): boxes do not depend on the window

# browse URL DOM_OUT [SCREENSHOT]: loads the page headless (software WebGL); the DOM after
# its scripts ran goes to DOM_OUT, the browser's log to DOM_OUT.log.
browse() {
  local url=$1 dom=$2 shot=${3:-}
  local common=(--headless --no-sandbox --disable-dev-shm-usage --enable-unsafe-swiftshader
                --use-angle=swiftshader --window-size=1200,750 --hide-scrollbars
                --virtual-time-budget=3000 --enable-logging=stderr --v=0
                --user-data-dir="$T/chromium-profile")
  timeout 90 "$CHROMIUM" "${common[@]}" --dump-dom "$url" >"$dom" 2>"$dom.log"
  if [ -n "$shot" ]; then
    timeout 90 "$CHROMIUM" "${common[@]}" --screenshot="$shot" "$url" >/dev/null 2>>"$dom.log"
  fi
}
body_attr() { grep -o "data-$2=\"[^\"]*\"" "$1" | head -n 1 | sed 's/.*="\(.*\)"/\1/'; }

# A replay loaded in the browser: ready, no JavaScript error in the page or the log.
check_page() {
  local what=$1 dom=$2
  check "$what: the page ran to the end (data-ready)" [ "$(body_attr "$dom" ready)" = 1 ]
  check "$what: no JavaScript error in the page" [ "$(body_attr "$dom" errors)" = 0 ]
  if grep -E 'CONSOLE.*(Uncaught|Error|error)' "$dom.log" >/dev/null; then
    fail "$what: the browser logged a JavaScript error"
    grep -E 'CONSOLE' "$dom.log" | head -3 | sed 's/^/    /'
  else
    pass
  fi
}

# --- a walking rollout with a push, a switch to the MPC and its log ----------------------
R=$T/walk
expect_exit 0 "$TROTLAB" rollout --robot hyq --vf 0.4 --duration 1.6 --settle 0.3 \
  --push 300@1.0+0.1 --switch C5@1.2 --mpc-log --out "$R" --replay
check "rollout --replay writes replay.html" [ -s "$R/replay.html" ]
check "the replay is self-contained: no script or stylesheet from elsewhere" \
  bash -c "! grep -Eq '<script[^>]+src=|<link[^>]+href=' '$R/replay.html'"
check "three.js is embedded" bash -c "grep -q 'REVISION=\"111\"' '$R/replay.html'"
check "the run's data is embedded (its status)" grep -Eq '"status": ?"ok"' "$R/replay.html"
check "the run's data is embedded (the push)" grep -Eq '"text": ?"300@1.0\+0.1"' "$R/replay.html"
expect_exit 0 "$TROTLAB" replay "$R" --out "$T/again.html"
check "trotlab replay of the folder gives the same bytes as rollout --replay" \
  cmp -s "$R/replay.html" "$T/again.html"
expect_exit 0 "$TROTLAB" replay "$R" --set replay.frame_rate=10 --out "$T/coarse.html"
check "replay.frame_rate thins the frames" \
  [ "$(stat -c %s "$T/coarse.html")" -lt "$(stat -c %s "$R/replay.html")" ]

if [ -z "$CHROMIUM" ]; then
  fail "chromium is not installed (scripts/install-deps.sh installs it)"
else
  URL="file://$R/replay.html"
  browse "$URL#t=0.5&pause=1&follow=0&size=$VIEW" "$T/a.dom" "$T/a.png"
  browse "$URL#t=1.8&pause=1&follow=0&size=$VIEW" "$T/b.dom" "$T/b.png"
  check_page "walk t=0.5" "$T/a.dom"
  check_page "walk t=1.8" "$T/b.dom"
  check "the page shows the frame asked for" [ "$(body_attr "$T/b.dom" time)" = 1.8000 ]
  BOX_A=$(body_attr "$T/a.dom" robot-box)
  BOX_B=$(body_attr "$T/b.dom" robot-box)
  check "the page reports the robot's screen box ($BOX_A, $BOX_B)" \
    bash -c "[[ '$BOX_A' =~ ^-?[0-9]+,-?[0-9]+,[0-9]+,[0-9]+$ && '$BOX_B' =~ ^-?[0-9]+,-?[0-9]+,[0-9]+,[0-9]+$ ]]"
  check "the robot moved on the screen (its box shifted)" [ "$BOX_A" != "$BOX_B" ]
  check "screenshots written" bash -c "[ -s '$T/a.png' ] && [ -s '$T/b.png' ]"
  SHARE=$($DIFF "$T/a.png" "$T/b.png" "$BOX_A" "$BOX_B" 2>&1)
  check "the robot's region differs between t=0.5 and t=1.8 (share $SHARE > 0.05)" \
    python3 -c "import sys; sys.exit(0 if float('$SHARE') > 0.05 else 1)"
  SAME=$($DIFF "$T/a.png" "$T/a.png" "$BOX_A" 2>&1)
  check "the comparison finds no change between a screenshot and itself ($SAME)" [ "$SAME" = 0.0000 ]
  # What changes is the robot: a corner of the view far from it (background) stays.
  SKY=$($DIFF "$T/a.png" "$T/b.png" 0,0,60,40 2>&1)
  check "a corner far from the robot does not change ($SKY < 0.01)" \
    python3 -c "import sys; sys.exit(0 if float('$SKY') < 0.01 else 1)"
  # Playing: the page advances on its own (no pause).
  browse "$URL#t=0.3&follow=1&speed=1&size=$VIEW" "$T/play.dom"
  check_page "playing" "$T/play.dom"
fi

# --- a terrain scenario: the heightmap as a mesh -----------------------------------------
S=$T/beams
expect_exit 0 "$TROTLAB" rollout --robot hyq --vf 0.3 --duration 0.6 --settle 0.2 \
  --scenario "$SRC/examples/scenario_beams.yaml" --out "$S" --replay
if [ -n "$CHROMIUM" ]; then
  browse "file://$S/replay.html#t=0.5&pause=1&size=$VIEW" "$T/s.dom" "$T/s.png"
  check_page "beams" "$T/s.dom"
  check "the scenario is drawn as a terrain mesh" [ "$(body_attr "$T/s.dom" terrain)" = mesh ]
fi

# --- a study: per-run replays with --replay, and trotlab replay --run --------------------
P=$T/push
expect_exit 0 "$TROTLAB" study push --robot hyq --controllers C1 --duration 1.0 \
  --set rollout.settle=0.2 --set study.pushes=1 --set study.push_first=0.8 --out "$P" --replay
check "study push --replay writes the run's replay" [ -s "$P/hyq_push_C1_replay.html" ]
expect_exit 0 "$TROTLAB" replay "$P" --run hyq_push_C1 --out "$T/run.html"
check "trotlab replay --run gives the study's bytes" cmp -s "$P/hyq_push_C1_replay.html" "$T/run.html"

# --- a URDF with box shapes on the trunk: those are drawn, not the inertia's box ----------
B=$T/boxbot
mkdir -p "$B"
cp "$SRC/models/hyq.yaml" "$B/boxbot.yaml"
python3 - "$SRC/models/hyq.urdf" "$B/boxbot.urdf" <<'PY'
import sys
text = open(sys.argv[1]).read()
shape = ('<visual><origin xyz="0.05 0 0.02" rpy="0 0 0"/><geometry><box size="0.93 0.37 0.17"/>'
         '</geometry></visual>')
text = text.replace('<link name="trunk">', '<link name="trunk">' + shape, 1)
open(sys.argv[2], "w").write(text)
PY
expect_exit 0 "$TROTLAB" rollout --robot "$B/boxbot.urdf" --duration 0.2 --settle 0.1 --out "$B/ro" --replay
check "the trunk's URDF box is drawn (size and place as written)" \
  grep -Eq '"trunk":\{"boxes":\[0.05,0,0.02,1,0,0,0,0.93,0.37,0.17\],"from_urdf":true\}' "$B/ro/replay.html"

# --- bad input ------------------------------------------------------------------------------
expect_rejected "$T/x.html" "$TROTLAB" replay "$T/nowhere" --out "$T/x.html"
expect_rejected "$T/x.html" "$TROTLAB" replay "$P" --out "$T/x.html"
check "a study folder without --run lists its runs" contains "$LAST_ERR" "hyq_push_C1"
expect_rejected "$T/x.html" "$TROTLAB" replay "$P" --run hyq_C9 --out "$T/x.html"
expect_rejected "$T/x.html" "$TROTLAB" replay "$R" --set replay.frame_rate=0 --out "$T/x.html"
expect_rejected "$T/x.html" "$TROTLAB" replay "$R" --set replay.three_js=/nonexistent/three.js \
  --out "$T/x.html"
check "a missing three.js names the package" contains "$LAST_ERR" "libjs-three"
mkdir -p "$T/broken"
cp "$R"/settings.yaml "$R"/summary.yaml "$R"/touchdowns.csv "$T/broken/"
head -c 20000 "$R/rollout.csv" >"$T/broken/rollout.csv"  # cut inside a row
expect_rejected "$T/x.html" "$TROTLAB" replay "$T/broken" --out "$T/x.html"
sed 's/^\([^,]*\),/\1,abc,/' "$R/rollout.csv" | head -n 50 | sed '1s/,abc,/,/' >"$T/broken/rollout.csv"
expect_rejected "$T/x.html" "$TROTLAB" replay "$T/broken" --out "$T/x.html"
# A bad value on a row the frames skip, and times that go back, are refused as well.
awk -F, 'BEGIN{OFS=","} NR==8 {$3="abc"} {print}' "$R/rollout.csv" >"$T/broken/rollout.csv"
expect_rejected "$T/x.html" "$TROTLAB" replay "$T/broken" --out "$T/x.html"
check "the bad cell is named with its line" contains "$LAST_ERR" "line 8"
awk -F, 'BEGIN{OFS=","} NR==9 {$1="0"} {print}' "$R/rollout.csv" >"$T/broken/rollout.csv"
expect_rejected "$T/x.html" "$TROTLAB" replay "$T/broken" --out "$T/x.html"
cp "$R/rollout.csv" "$T/broken/rollout.csv"
printf 'leg,t_liftoff[s]\n"LF,1\n' >"$T/broken/touchdowns.csv"
expect_rejected "$T/x.html" "$TROTLAB" replay "$T/broken" --out "$T/x.html"
check "a malformed touchdowns.csv is named" contains "$LAST_ERR" "touchdowns.csv"
expect_exit 2 "$TROTLAB" replay "$R" --out "$T"  # a folder where the file must go

echo "replay_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
