#!/usr/bin/env bash
# The installed tool: `cmake --install` into a temporary prefix, then the installed binary,
# run from / with no trotlab variable in the environment, finds its models, plots and
# examples under the prefix (the provenance names the URDF it loaded; the terrain study's
# default scenario is the prefix's), not in the source tree it was built from. And a
# project of its own (tests/consumer) builds against the installed libraries and runs.
#
# usage: install_test.sh BUILD_DIR SCRATCH_DIR
set -u
BUILD=$(realpath "${1:?usage: install_test.sh BUILD_DIR SCRATCH_DIR}")
SCRATCH=${2:?scratch dir}
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$(realpath "$SCRATCH")
# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

P=$T/prefix
expect_exit 0 cmake --install "$BUILD" --prefix "$P"
for f in bin/trotlab share/trotlab/models/hyq.urdf share/trotlab/plots/rollout.gp \
  share/trotlab/plots/replay.html \
  share/trotlab/examples/scenario_beams.yaml share/trotlab/examples/slurm/submit.sh; do
  check "installed $f" test -s "$P/$f"
done
check "installed scripts stay executable" test -x "$P/share/trotlab/examples/slurm/submit.sh"
run() { (cd / && env -u TROTLAB_DATA_DIR -u TROTLAB_PLOTS_DIR "$P/bin/trotlab" "$@"); }
expect_exit 0 run rollout --robot hyq --duration 0.3 --out "$T/ro"
check "the installed tool loads the prefix's model" contains "$T/ro/settings.yaml" "$P/share/trotlab/models/hyq.urdf"
if command -v gnuplot >/dev/null 2>&1; then
  check "the installed tool plots with the prefix's scripts" test -s "$T/ro/rollout.png"
fi
expect_exit 0 run replay "$T/ro"
check "the installed tool writes a replay with the prefix's viewer" test -s "$T/ro/replay.html"
expect_exit 0 run study terrain --robot hyq --set controllers=[C1] --set study.trials=1 \
  --set rollout.duration=0.3 --out "$T/terr"
check "the terrain study's default scenario is the prefix's" contains "$T/terr/settings.yaml" "$P/share/trotlab/examples/scenario_beams.yaml"
expect_exit 0 env TROTLAB_DATA_DIR="$P/share/trotlab" "$BUILD/trotlab" rollout --robot hyq --duration 0.3 --out "$T/ro_env"
check "TROTLAB_DATA_DIR points the build-tree binary at another data folder" contains "$T/ro_env/settings.yaml" "$P/share/trotlab/models/hyq.urdf"

# Another CMake project uses the installed libraries: find_package(trotlab), trotlab::trotlab.
SRC=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/consumer
check "installed the CMake package" test -s "$P/lib/cmake/trotlab/trotlabConfig.cmake"
if cmake -S "$SRC" -B "$T/consumer" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_BUILD_TYPE=Release >"$T/consumer.log" 2>&1 &&
  cmake --build "$T/consumer" >>"$T/consumer.log" 2>&1; then
  pass
  expect_exit 0 env TROTLAB_DATA_DIR="$P/share/trotlab" "$T/consumer/consumer"
  check "the consumer ran a rollout through the library" contains "$LAST_OUT" "status ok"
else
  fail "a project using find_package(trotlab) did not build"
  tail -5 "$T/consumer.log" | sed 's/^/    /'
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
