#!/usr/bin/env bash
# One shard of a trotlab sweep per Slurm array task; submit.sh chains the merge after them.
#   sbatch --array=1-N sweep.sbatch SPEC.yaml OUT_DIR [TROTLAB]
# Task I of N runs `trotlab sweep --shard I/N` into OUT_DIR/shard_I, with --resume: a task
# that is requeued (preempted, node failure) continues its shard where it stopped.
#SBATCH --job-name=trotlab-sweep
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
set -euo pipefail
SPEC=${1:?usage: sbatch --array=1-N sweep.sbatch SPEC.yaml OUT_DIR [TROTLAB]}
OUT=${2:?output directory}
TROTLAB=${3:-trotlab}
I=${SLURM_ARRAY_TASK_ID:?run as a Slurm array job (sbatch --array=1-N)}
N=${SLURM_ARRAY_TASK_COUNT:?run as a Slurm array job}
mkdir -p "$OUT"
exec "$TROTLAB" sweep --config "$SPEC" --out "$OUT/shard_$I" --shard "$I/$N" --resume \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
