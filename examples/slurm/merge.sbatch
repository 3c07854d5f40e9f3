#!/bin/bash
# Joins the shards of a sweep once every array task has succeeded.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID examples/slurm/merge.sbatch OUT_DIR
#
# Writes OUT_DIR/merged: samples.csv and summary.json identical to the
# unsharded run's, the figures and sweep.html. A missing shard fails the
# job (exit 2) and names it.
#SBATCH --job-name=hydroservo-sweep-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=hydroservo-sweep-merge-%j.out
set -euo pipefail
out=${1:?usage: sbatch merge.sbatch OUT_DIR}
"${HYDROSERVO:-hydroservo}" sweep-merge "$out"/shard-*/ --out "$out/merged"
