#!/usr/bin/env bash
# Scale-out of `trotlab sweep` on real engines: a single-node Slurm cluster (munged,
# slurmctld, slurmd from Debian, started here on localhost with a private config, stopped
# afterwards by PID) runs examples/slurm/submit.sh (an array job of shards, then a dependent
# merge job); and the README's GNU parallel one-liner. Both merged results must equal the
# single-process sweep byte for byte. Needs root (the daemons) and exits 77 (skipped) when
# Slurm, munge or GNU parallel are not installed.
#
# usage: scaleout_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR
set -u

TROTLAB=$(realpath "${1:?usage: scaleout_test.sh TROTLAB_BINARY SCRATCH_DIR SOURCE_DIR}")
SCRATCH=${2:?scratch dir}
SRC=$(realpath "${3:?source dir}")
for tool in munged slurmctld slurmd sbatch squeue sinfo parallel runuser; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "skipped: $tool is not installed (scripts/install-deps.sh installs it)"
    exit 77
  fi
done
if [ "$(id -u)" -ne 0 ]; then
  echo "skipped: starting munged and the Slurm daemons needs root"
  exit 77
fi
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
T=$(realpath "$SCRATCH")
# shellcheck source=tests/test_lib.sh
source "$SRC/tests/test_lib.sh"

cat >"$T/spec.yaml" <<'EOF'
settings:
  rollout: {duration: 0.6, settle: 0.2, ramp: 0.2}
  command: {vf: 0.3}
robots: [hyq]
controllers: [C1, C5]
seeds: [1, 2]
parameters:
  grid: {gait.step_frequency: [1.4, 1.8]}
EOF
expect_exit 0 "$TROTLAB" sweep --config "$T/spec.yaml" --out "$T/single" --jobs 2

# ---- GNU parallel: the README's one-liner ---------------------------------------------------
(cd "$T" && parallel "$TROTLAB" sweep --config spec.yaml --out par/shard{} --shard {}/3 --jobs 1 \
  ::: 1 2 3 >/dev/null 2>&1 && "$TROTLAB" sweep merge --out par/merged par/shard* >/dev/null 2>&1)
check "GNU parallel shards, merged, equal the single-process sweep" same_results "$T/single" "$T/par/merged"

# ---- a private single-node Slurm cluster ----------------------------------------------------
PIDS=()
MUNGE_STARTED=0
M=""
stop_all() {
  local p
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${PIDS[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  if [ "$MUNGE_STARTED" -eq 1 ] && [ -f "$M/munged.pid" ]; then
    kill "$(cat "$M/munged.pid")" 2>/dev/null
    sleep 0.3
    rm -rf "$M"
  fi
}
trap stop_all EXIT

# munged: as the munge user (as root it refuses), on the default socket unless one runs.
if ! [ -S /run/munge/munge.socket.2 ] || ! pgrep -x munged >/dev/null; then
  install -d -o munge -g munge -m 0755 /run/munge
  # Its files in a folder the munge user can reach: the scratch folder may sit below a
  # private (0700) temporary folder.
  M=$(mktemp -d /tmp/trotlab-munge.XXXXXX)
  chown munge:munge "$M"
  chmod 0700 "$M"
  runuser -u munge -- munged --pid-file="$M/munged.pid" --log-file="$M/munged.log" \
    --seed-file="$M/munged.seed" || { echo "FAIL: munged did not start"; exit 1; }
  MUNGE_STARTED=1
  # munged daemonises; its pid file (in a folder of the munge user) is how it is stopped.
  for _ in $(seq 1 50); do [ -S /run/munge/munge.socket.2 ] && break; sleep 0.1; done
fi
check "munged is up" test -S /run/munge/munge.socket.2

HOST=$(hostname -s)
CONF=$T/slurm.conf
mkdir -p "$T/state" "$T/spool"
cat >"$CONF" <<EOF
ClusterName=trotlabtest
SlurmctldHost=$HOST
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
NodeName=$HOST CPUs=2 State=UNKNOWN
PartitionName=trotlab Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$CONF
slurmctld -D -f "$CONF" >"$T/slurmctld.out" 2>&1 &
PIDS+=($!)
sleep 1
slurmd -D -f "$CONF" >"$T/slurmd.out" 2>&1 &
PIDS+=($!)
idle=0
for _ in $(seq 1 100); do
  if sinfo -h -o %T 2>/dev/null | grep -q idle; then idle=1; break; fi
  sleep 0.2
done
check "the Slurm node is idle" test "$idle" -eq 1
if [ "$idle" -ne 1 ]; then
  tail -5 "$T/slurmctld.log" "$T/slurmd.log" 2>/dev/null | sed 's/^/    /'
fi

# The array job (3 shards) and its dependent merge job.
expect_exit 0 bash "$SRC/examples/slurm/submit.sh" "$T/spec.yaml" "$T/slurm" 3 "$TROTLAB"
done=0
for _ in $(seq 1 600); do  # up to 2 minutes
  if [ -z "$(squeue -h 2>/dev/null)" ] && [ -e "$T/slurm/merge.log" ]; then done=1; break; fi
  sleep 0.2
done
check "the array and merge jobs finished" test "$done" -eq 1
check "each array task ran its shard" test -s "$T/slurm/shard_3/sweep_runs.csv"
check "Slurm array shards, merged by the dependent job, equal the single-process sweep" \
  same_results "$T/single" "$T/slurm/merged"
if ! same_results "$T/single" "$T/slurm/merged"; then
  tail -3 "$T"/slurm/*.log 2>/dev/null | sed 's/^/    /'
fi

stop_all
trap - EXIT
for p in "${PIDS[@]}"; do
  check "daemon $p stopped" bash -c "! kill -0 $p 2>/dev/null"
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
