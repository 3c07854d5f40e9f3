#!/bin/bash
# One shard of a hydroservo sweep per array task.
#
#   sbatch --array=0-7 examples/slurm/sweep.sbatch SWEEP_FILE OUT_DIR
#
# Task I of N runs `hydroservo sweep --shard I/N` into OUT_DIR/shard-I;
# `merge.sbatch` (submitted by `submit.sh` with a dependency on this array)
# joins them. Set HYDROSERVO to the binary when it is not on the PATH.
#SBATCH --job-name=hydroservo-sweep
#SBATCH --array=0-3
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=hydroservo-sweep-%A_%a.out
set -euo pipefail
sweep=${1:?usage: sbatch sweep.sbatch SWEEP_FILE OUT_DIR}
out=${2:?usage: sbatch sweep.sbatch SWEEP_FILE OUT_DIR}
"${HYDROSERVO:-hydroservo}" sweep "$sweep" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --out "$out/shard-$SLURM_ARRAY_TASK_ID" --quiet
