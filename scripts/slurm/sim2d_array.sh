#!/usr/bin/env bash
# One loom sim2d (or sim3d) sweep traced as a Slurm job array, one shard per task
# (docs/cluster.md). From the repository's root (or with LOOM=/path/to/loom):
#
#   sbatch --array=1-N scripts/slurm/sim2d_array.sh OUT_DIR [sim2d flags...]
#   # when every task has finished:
#   build/loom merge OUT_DIR/part-*-of-N.json --out sweep.json
#
# Task K writes OUT_DIR/part-K-of-N.json (loom.sim2d-part/1); the merged file holds the
# bytes one unsharded `loom sim2d [flags...]` would write. LOOM_COMMAND=sim3d traces a
# sim3d sweep instead. Each task uses the CPUs Slurm gives it (--cpus-per-task); its
# result does not depend on them. A failed or cancelled task is rerun alone
# (sbatch --array=K ...): merge names the missing or unfinished shard.
#SBATCH --job-name=loom-sim2d
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=loom-sim2d-%A_%a.log
set -euo pipefail

if [[ $# -lt 1 || -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
    echo "usage: sbatch --array=1-N $0 OUT_DIR [sim2d flags...]" >&2
    exit 2
fi
out_dir=$1
shift
# Shards are numbered from 1 whatever the array's first index.
first=${SLURM_ARRAY_TASK_MIN:-1}
count=${SLURM_ARRAY_TASK_COUNT:-$((${SLURM_ARRAY_TASK_MAX:-1} - first + 1))}
index=$((SLURM_ARRAY_TASK_ID - first + 1))
mkdir -p "$out_dir"
exec "${LOOM:-build/loom}" "${LOOM_COMMAND:-sim2d}" "$@" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$index/$count" --out "$out_dir/part-$index-of-$count.json"
