#!/usr/bin/env bash
# The README's commands, run as written from a fresh clone: every ```sh block of README.md,
# in order (lines ending in a backslash joined; blank and comment lines left out), in a
# scratch working folder that holds symlinks to the source tree's entries and `build` ->
# the binary's folder, so `build/trotlab ... --out out/x` writes into the scratch folder and
# nothing into the source tree. Each run is made short with overrides of the settings tree
# (--set, or the value of the flag the command already gives: a key may be given once) or
# fewer runs (--shard, --max-evals); see short_overrides. Each command must exit 0, or the
# code a trailing `# exit N` on its README line names. Blocks that are not commands are
# ```text or ```yaml; an unmarked fence is an error. The commands of the set-up (make ...)
# and of installing are skipped, each with its reason (SKIPS).
#
# usage: readme_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR
set -euo pipefail

TROTLAB=${1:?usage: readme_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR}
SCRATCH=${2:?scratch dir}
SRC=${3:?source dir}
[ -x "$TROTLAB" ] || { echo "FAIL: $TROTLAB is not an executable"; exit 1; }
BIN_DIR=$(cd "$(dirname "$TROTLAB")" && pwd)
[ "$(basename "$TROTLAB")" = trotlab ] || { echo "FAIL: the README calls build/trotlab, not $TROTLAB"; exit 1; }
SRC=$(cd "$SRC" && pwd)
README=$SRC/README.md
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
SCRATCH=$(cd "$SCRATCH" && pwd)
T=$SCRATCH
# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"
skipped=0
cmd_passed=0
cmd_failed=0
START=$(date +%s.%N)

# ---- the working folder: a fresh clone after the build ----------------------------------------
W=$SCRATCH/work
mkdir -p "$W" "$SCRATCH/logs"
for entry in "$SRC"/* "$SRC"/.[!.]*; do
  [ -e "$entry" ] || continue
  name=$(basename "$entry")
  case $name in .git | build | build-* | out) continue ;; esac  # not in a fresh clone
  ln -s "$entry" "$W/$name"
done
ln -s "$BIN_DIR" "$W/build"

# Files of the source tree (but .git and the build folders) before the commands run: a
# command that writes through a symlink into the source tree shows as a new file (one under
# out/ or an --out folder of the README, or an output list or temporary file of trotlab; other
# new files may be someone's work in the same tree).
source_files() {
  find "$SRC" \( -path "$SRC/.git" -o -path "$SRC/build" -o -path "$SRC/build-*" \) -prune \
    -o -type f -print | LC_ALL=C sort
}
source_files >"$SCRATCH/source_before.txt"
# ere STRING: STRING as a literal in an extended regular expression.
ere() { sed 's/[][\\.*^$(){}+?|]/\\&/g' <<<"$1"; }

# ---- what is skipped, and why --------------------------------------------------------------
# skip_reason CMD: prints why CMD is not run (nothing: it runs).
skip_reason() {
  case $1 in
    "make demo"*) echo "installs missing packages as root (apt-get) and builds the tree; its study is the README's leg-inertia --config command, which runs" ;;
    "make test"*) echo "the whole suite, this test included" ;;
    "make tsan"*) echo "a ThreadSanitizer build of the tree (long)" ;;
    "make install"*) echo "needs root and writes into PREFIX (tests/install_test.sh installs into a scratch prefix)" ;;
    "make bench"*) echo "benchmarks (long runs)" ;;
    "make docs"*) echo "regenerates the docs/ figures (long runs)" ;;
    "cmake --install"* | "sudo cmake --install"*) echo "installs into a prefix, needs root (tests/install_test.sh covers it)" ;;
    "cmake"*"tests/consumer"*) echo "builds the consumer project against an installed trotlab (tests/install_test.sh covers it)" ;;
  esac
}

# ---- short runs ---------------------------------------------------------------------------
# The flag of a settings key, where the subcommands have one (the key is then given by it).
declare -A FLAG_OF=(
  [rollout.duration]=--duration [rollout.settle]=--settle [study.segment]=--segment
  [study.trials]=--trials [margin.maps]=--maps [dataset.count]=--n
  [leg_inertia.cycles]=--cycles
)

# config_of CMD: the --config file of CMD (relative to the working folder), or nothing.
config_of() {
  local re='--config[[:space:]=]+([^[:space:]]+)'
  if [[ $1 =~ $re ]]; then echo "${BASH_REMATCH[1]}"; fi
}

# has_timed_events CMD: CMD or its config has pushes or switches at fixed times, which bound
# its duration from below.
has_timed_events() {
  local cfg
  [[ $1 == *--push* || $1 == *--switch* || $1 == *--export-qp* ]] && return 0
  cfg=$(config_of "$1")
  [ -n "$cfg" ] && [ -f "$W/$cfg" ] && grep -Eq '(pushes|switches):' "$W/$cfg" && return 0
  return 1
}

# short_overrides SUBCOMMAND CMD: the overrides that make a run of SUBCOMMAND short, as
# KEY=VALUE (settings key) or --FLAG=VALUE.
SHORT_ROLLOUT="rollout.duration=0.5 rollout.settle=0.2 rollout.ramp=0.2"
short_overrides() {
  local sub=$1 cmd=$2
  case $sub in
    rollout)  # pushes and switches at their README times need the run as long as written (~1 s)
      has_timed_events "$cmd" || echo "$SHORT_ROLLOUT" ;;
    "study compensation") echo "$SHORT_ROLLOUT study.segment=0.5 study.transition=0.1" ;;
    "study push")  # the three pushes moved into the short run
      echo "rollout.duration=1.2 rollout.settle=0.2 rollout.ramp=0.2 study.push_first=0.5 study.push_interval=0.3" ;;
    "study terrain") echo "rollout.duration=1 rollout.settle=0.2 study.trials=1" ;;
    "study mismatch")  # one push in the short run
      echo "rollout.duration=1.2 rollout.settle=0.2 rollout.ramp=0.2 study.push_first=0.5 study.pushes=1" ;;
    "study margin") echo "margin.maps=20" ;;
    "heightmaps generate") echo "dataset.count=20" ;;
    leg-inertia) echo "leg_inertia.cycles=1" ;;
    sweep)  # a spec's pushes bound its durations: then one run in 37 (every scenario and robot)
      if ! has_timed_events "$cmd"; then echo "$SHORT_ROLLOUT"
      elif [[ $cmd != *--shard* ]]; then echo "--shard=1/37"; fi ;;
    tune)
      echo "--max-evals=2"
      has_timed_events "$cmd" || echo "$SHORT_ROLLOUT" ;;
  esac
}

# shorten CMD: CMD with the short-run overrides of every trotlab call in it, inserted right
# after `build/trotlab SUBCOMMAND`, or as the value of a flag CMD already gives.
shorten() {
  local cmd=$1 sub item key val flag ins mark=$'\x01'
  local subs
  subs=$(grep -oE 'build/trotlab (study [a-z-]+|heightmaps [a-z-]+|sweep merge|[a-z-]+)' <<<"$cmd" |
    sed 's#^build/trotlab ##' | sort -u) || true
  while IFS= read -r sub; do
    [ -n "$sub" ] || continue
    ins=""
    for item in $(short_overrides "$sub" "$cmd"); do
      key=${item%%=*}
      val=${item#*=}
      if [[ $key == --* ]]; then flag=$key; else flag=${FLAG_OF[$key]:-}; fi
      if [ -n "$flag" ] && [[ " $cmd " =~ [[:space:]]${flag}[[:space:]=] ]]; then
        cmd=$(sed -E "s#(^|[[:space:]])${flag}([[:space:]]+|=)[^[:space:]]+#\\1${flag} ${val}#g" <<<"$cmd")
      elif [[ $key == --* ]]; then
        ins+=" $key $val"
      else
        ins+=" --set $key=$val"
      fi
    done
    [ -n "$ins" ] || continue
    cmd=${cmd//"build/trotlab sweep merge"/"build/trotlab ${mark}"}  # not "sweep" of "sweep merge"
    cmd=${cmd//"build/trotlab $sub"/"build/trotlab $sub$ins"}
    cmd=${cmd//"build/trotlab ${mark}"/"build/trotlab sweep merge"}
  done <<<"$subs"
  echo "$cmd"
}

# ---- the README's blocks ----------------------------------------------------------------
# One record per line: CMD<TAB>LINE<TAB>COMMAND (a ```sh block's command, continuations
# joined) or FENCE<TAB>LINE<TAB>LANG (an opening fence whose language is not sh, text or
# yaml: a bash or console block would otherwise go unrun).
extract() {
  awk '
    function trim(s) { sub(/^[[:space:]]+/, "", s); sub(/[[:space:]]+$/, "", s); return s }
    /^[[:space:]]*```/ {
      if (!inside) {
        lang = trim($0); sub(/^```/, "", lang); lang = trim(lang); inside = 1
        if (lang != "sh" && lang != "text" && lang != "yaml") printf "FENCE\t%d\t%s\n", NR, lang
      } else {
        inside = 0
        if (cont != "") printf "CMD\t%d\t%s\n", first, cont
        cont = ""
      }
      next
    }
    inside && lang == "sh" {
      line = trim($0)
      if (cont == "") { first = NR; if (line ~ /^#/ || line == "") next }
      else line = cont " " line
      if (line ~ /\\$/) { sub(/[[:space:]]*\\$/, "", line); cont = line; next }
      cont = ""
      printf "CMD\t%d\t%s\n", first, line
    }' "$README"
}

LINES=()
CMDS=()
while IFS=$'\t' read -r kind line text; do
  case $kind in
    FENCE) fail "README.md:$line: a fence marked '${text}' (\`\`\`sh for commands, run by this test; \`\`\`text or \`\`\`yaml for others)" ;;
    CMD) LINES+=("$line"); CMDS+=("$text") ;;
  esac
done < <(extract)
check "README.md has \`\`\`sh blocks" test "${#CMDS[@]}" -gt 0

# Every command writes into a folder of its own.
declare -A OUT_LINE=()
for i in "${!CMDS[@]}"; do
  [ -n "$(skip_reason "${CMDS[$i]}")" ] && continue
  for o in $(grep -oE -- '--out[[:space:]=]+[^[:space:]]+' <<<"${CMDS[$i]}" | sed -E 's/^--out[[:space:]=]+//'); do
    if [ -n "${OUT_LINE[$o]:-}" ]; then
      fail "README.md:${LINES[$i]}: --out $o is also the --out of README.md:${OUT_LINE[$o]}"
    else
      OUT_LINE[$o]=${LINES[$i]}
    fi
  done
done

# ---- run them, in order ------------------------------------------------------------------
for i in "${!CMDS[@]}"; do
  cmd=${CMDS[$i]}
  where="README.md:${LINES[$i]}"
  reason=$(skip_reason "$cmd")
  if [ -n "$reason" ]; then
    skipped=$((skipped + 1))
    echo "SKIP  $where  $cmd"
    echo "      why: $reason"
    continue
  fi
  want=0
  if [[ $cmd =~ \#[[:space:]]*exit[[:space:]]+([0-9]+)[[:space:]]*$ ]]; then want=${BASH_REMATCH[1]}; fi
  run=$(shorten "$cmd")
  log=$SCRATCH/logs/line${LINES[$i]}
  t0=$(date +%s.%N)
  rc=0
  (cd "$W" && timeout 150 bash -c "$run") </dev/null >"$log.stdout" 2>"$log.stderr" || rc=$?
  secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  if [ "$rc" -eq "$want" ]; then
    pass
    cmd_passed=$((cmd_passed + 1))
    echo "PASS  $where  [${secs} s]  $cmd"
  else
    failed=$((failed + 1))
    cmd_failed=$((cmd_failed + 1))
    echo "FAIL  $where  [${secs} s]  exit $rc (want $want): $cmd"
    [ "$rc" -eq 124 ] && echo "      timed out after 150 s"
    [ "$rc" -eq 127 ] && echo "      a program is missing (scripts/install-deps.sh installs what the README needs)"
    sed 's/^/      stderr: /' "$log.stderr" | tail -n 8
  fi
  [ "$run" = "$cmd" ] || echo "      ran:  $run"
done

# ---- nothing in the source tree ----------------------------------------------------------
source_files >"$SCRATCH/source_after.txt"
ours="^$(ere "$SRC")/out/|/\\.trotlab-outputs\$|\\.tmp\\.[0-9]+\$"
for o in "${!OUT_LINE[@]}"; do ours+="|^$(ere "$SRC/${o%/}")(/|\$)"; done
new=$(LC_ALL=C comm -13 "$SCRATCH/source_before.txt" "$SCRATCH/source_after.txt" | grep -E "$ours") || true
if [ -z "$new" ]; then
  pass
else
  fail "the commands wrote into the source tree: $(head -n 5 <<<"$new" | tr '\n' ' ')"
fi

secs=$(awk -v a="$START" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }')
echo "readme_test: ${#CMDS[@]} README commands: $cmd_passed passed, $cmd_failed failed, $skipped skipped;" \
  "other checks: $((passed - cmd_passed)) passed, $((failed - cmd_failed)) failed; ${secs} s"
[ "$failed" -eq 0 ]
