#!/usr/bin/env bash
# URDF quadrupeds as published (tests/robots_test.sh): models/gen_urdf.py --test-robots writes
# three made-up robots in the styles of the common model collections (12 kg, Unitree names,
# a dummy root link with a placeholder inertia, separate foot links; 30 kg, mesh-only feet
# and a foot radius in the sidecar; 50 kg, sensor links with placeholder inertias, knee axes
# along -y). Each must load (`robot check` says how each foot was found and what the scaled
# defaults are), stand 5 s and trot 10 s on flat ground at its own Froude-scaled speed on
# defaults only, without falling, mean speed within 10 % of the command.
#
# usage: robots_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR
set -u
TROTLAB=${1:?usage: robots_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR}
SCRATCH=${2:?scratch dir}
SRC=${3:?source dir}
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$SCRATCH
# shellcheck source=tests/test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_lib.sh"

expect_exit 0 python3 "$SRC/models/gen_urdf.py" --test-robots "$T/robots"
for r in quad12 quad30 quad50; do
  check "$r.urdf written" test -s "$T/robots/$r.urdf"
done

# What the loader understood.
expect_exit 0 "$TROTLAB" robot check "$T/robots/quad12.urdf"
cp "$LAST_OUT" "$T/quad12.check"
check "quad12: 12 kg" contains "$T/quad12.check" '^mass: 12\.0000'
check "quad12: Unitree joint names in trotlab's order" contains "$T/quad12.check" 'HAA: {urdf: "RL_hip_joint"'
check "quad12: the dummy root and the trunk are one body" contains "$T/quad12.check" 'fixed_links: \["trunk"\]'
check "quad12: the foot sphere on the separate foot link" contains "$T/quad12.check" 'foot: {link: "FL_foot", radius: 0.0200, centre: \[0.0000, 0.0000, -0.2000\], found: "sphere collision"}'
check "quad12: a light robot gets faster control and MPC rates" contains "$T/quad12.check" '^  control_rate: 1000 '
check "quad12: MPC rate" contains "$T/quad12.check" '^  mpc.rate: 100 '
check "quad12: and a shorter plant step" contains "$T/quad12.check" '^  plant.time_step: 0.000639'
expect_exit 0 "$TROTLAB" robot check "$T/robots/quad30.urdf"
cp "$LAST_OUT" "$T/quad30.check"
check "quad30: mesh feet found through the sidecar" contains "$T/quad30.check" "found: \"sidecar foot_link_suffix '_FOOT', sidecar foot_radius\""
check "quad30: radius from the sidecar" contains "$T/quad30.check" 'foot: {link: "LF_FOOT", radius: 0.0300'
expect_exit 0 "$TROTLAB" robot check "$T/robots/quad50.urdf"
cp "$LAST_OUT" "$T/quad50.check"
check "quad50: sensor links folded into the trunk" contains "$T/quad50.check" 'fixed_links: \["camera_link", "imu_link"\]'
check "quad50: feet on the lower legs" contains "$T/quad50.check" 'foot: {link: "FL_lower_leg", radius: 0.0250'

# Stand 5 s, then trot 10 s at the Froude-scaled speed, on defaults only.
for rc in quad12:C1 quad12:C5 quad30:C1 quad30:C5 quad50:C1 quad50:C5; do
  r=${rc%%:*}
  c=${rc##*:}
  v=$(awk '/^froude_speed:/ {print $2}' "$T/$r.check")
  out="$T/run_${r}_$c"
  expect_exit 0 "$TROTLAB" rollout --robot "$T/robots/$r.urdf" --controller "$c" --vf "$v" \
    --set rollout.settle=5 --duration 10 --out "$out"
  check "$r $c: did not fall" contains "$out/summary.yaml" '^status: ok'
  mean=$(awk '/^mean_vx:/ {print $2}' "$out/summary.yaml")
  check "$r $c: mean speed $mean within 10 % of $v m/s" \
    awk -v m="$mean" -v v="$v" 'BEGIN { d = m - v; if (d < 0) d = -d; exit !(d <= 0.1 * v) }'
done

echo "robots_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
