# Helpers of the end-to-end scripts (sourced): counters, expect_exit, check,
# expect_rejected, contains. The script sets T (scratch folder) first.
LAST_OUT=$T/last.stdout
LAST_ERR=$T/last.stderr
passed=0
failed=0

pass() { passed=$((passed + 1)); }
fail() {
  failed=$((failed + 1))
  echo "FAIL: $*"
}

# expect_exit CODE cmd...: runs cmd (stdout/stderr kept in $LAST_OUT/$LAST_ERR), checks the
# exit code and, for code 2, that stderr is a single line starting with "trotlab: error:".
expect_exit() {
  local want=$1
  shift
  "$@" >"$LAST_OUT" 2>"$LAST_ERR"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    fail "exit $got (want $want): $*"
    sed 's/^/    stderr: /' "$LAST_ERR" | head -5
    return 1
  fi
  if [ "$want" -eq 2 ]; then
    local lines
    lines=$(wc -l <"$LAST_ERR")
    if [ "$lines" -ne 1 ] || ! head -n 1 "$LAST_ERR" | grep -q '^trotlab: error:'; then
      fail "stderr is not one 'trotlab: error:' line ($lines lines): $*"
      sed 's/^/    stderr: /' "$LAST_ERR" | head -5
      return 1
    fi
  fi
  pass
  return 0
}

# check DESCRIPTION test-args...: one assertion with the shell's test.
check() {
  local what=$1
  shift
  if "$@"; then pass; else fail "$what"; fi
}

# expect_rejected OUT cmd...: exit 2 (as expect_exit) and the path OUT does not exist after.
expect_rejected() {
  local out=$1
  shift
  rm -rf "$out"
  expect_exit 2 "$@"
  if [ -e "$out" ]; then fail "output $out was created by: $*"; else pass; fi
}

contains() { grep -q -- "$2" "$1"; }

# same_results A B: two sweep folders hold the same deterministic results (the journal and
# sweep_timing.csv hold this machine's timings and completion order).
SWEEP_RESULTS=(sweep_runs.csv sweep_points.csv)
same_results() {
  local f
  for f in "${SWEEP_RESULTS[@]}"; do cmp -s "$1/$f" "$2/$f" || return 1; done
  return 0
}
