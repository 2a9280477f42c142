#!/usr/bin/env bash
# Submits a trotlab sweep to Slurm: an array of N shard tasks, then the merge once all of
# them succeeded. Prints the two job ids.
#   examples/slurm/submit.sh SPEC.yaml OUT_DIR N [TROTLAB] [extra sbatch options...]
set -euo pipefail
SPEC=$(realpath "${1:?usage: submit.sh SPEC.yaml OUT_DIR N [TROTLAB] [sbatch options...]}")
OUT=$(realpath -m "${2:?output directory}")
N=${3:?number of shards}
TROTLAB=$(command -v "${4:-trotlab}")
shift $(($# < 4 ? $# : 4))
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$OUT"
array=$(sbatch --parsable --array="1-$N" --output="$OUT/shard_%a.log" "$@" \
  "$HERE/sweep.sbatch" "$SPEC" "$OUT" "$TROTLAB")
merge=$(sbatch --parsable --dependency="afterok:${array%%;*}" --output="$OUT/merge.log" "$@" \
  "$HERE/merge.sbatch" "$OUT" "$N" "$TROTLAB")
echo "array job ${array%%;*}, merge job ${merge%%;*}: results in $OUT/merged"
