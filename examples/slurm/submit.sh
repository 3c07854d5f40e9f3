#!/usr/bin/env bash
# Submits a sweep as a Slurm array of N shards and a merge job that runs
# when all of them succeeded.
#
#   examples/slurm/submit.sh SWEEP_FILE OUT_DIR N [--wait]
#
# With --wait it returns when the merge has finished, with its exit code.
# The jobs inherit the environment (HYDROSERVO, PATH).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
sweep=${1:?usage: submit.sh SWEEP_FILE OUT_DIR N [--wait]}
out=${2:?usage: submit.sh SWEEP_FILE OUT_DIR N [--wait]}
n=${3:?usage: submit.sh SWEEP_FILE OUT_DIR N [--wait]}
wait=()
[ "${4:-}" = "--wait" ] && wait=(--wait)
mkdir -p "$out/logs"
array=$(sbatch --parsable --array="0-$((n - 1))" --chdir="$PWD" --output="$out/logs/shard-%a.log" \
    "$here/sweep.sbatch" "$sweep" "$out")
echo "array job $array: $n shards" >&2
sbatch --parsable "${wait[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes --chdir="$PWD" \
    --output="$out/logs/merge.log" "$here/merge.sbatch" "$out"
