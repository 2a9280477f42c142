#!/usr/bin/env bash
# Merges the N shard folders of a sweep run by sweep.sbatch into OUT_DIR/merged.
#   sbatch --dependency=afterok:<array job id> merge.sbatch OUT_DIR N [TROTLAB]
#SBATCH --job-name=trotlab-merge
#SBATCH --ntasks=1
set -euo pipefail
OUT=${1:?usage: sbatch merge.sbatch OUT_DIR N [TROTLAB]}
N=${2:?number of shards}
TROTLAB=${3:-trotlab}
shards=()
for i in $(seq 1 "$N"); do shards+=("$OUT/shard_$i"); done
exec "$TROTLAB" sweep merge --out "$OUT/merged" "${shards[@]}"
