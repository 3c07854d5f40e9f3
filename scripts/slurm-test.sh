#!/usr/bin/env bash
# The sweep on a real Slurm cluster: starts a single-node cluster
# (scripts/slurm-local.sh), runs a small sweep unsharded and as a Slurm
# array of 4 shards with a dependent merge (examples/slurm/submit.sh, which
# waits with `sbatch --wait`), and checks that the merge is the unsharded
# run byte for byte. Stops the daemons it started. Skips (exit 0) only when
# the Slurm packages cannot be installed.
#
#   scripts/slurm-test.sh [PATH_TO_HYDROSERVO]   (default target/release/hydroservo)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
bin=$(realpath "${1:-${CARGO_TARGET_DIR:-target}/release/hydroservo}")
work=$(mktemp -d "${TMPDIR:-/tmp}/hydroservo-slurm-test.XXXXXX")
export SLURM_LOCAL_DIR=$work/slurm
start=$(date +%s.%N)

set +e
conf=$(scripts/slurm-local.sh start)
rc=$?
set -e
if [ $rc -eq 3 ]; then
    echo "SKIP slurm test: the Slurm packages (slurmctld slurmd slurm-client munge) cannot be installed here"
    exit 0
fi
[ $rc -eq 0 ] || { echo "slurm test: the cluster did not start" >&2; exit 1; }
trap '"$root/scripts/slurm-local.sh" stop; [ -n "${SLURM_TEST_KEEP:-}" ] || rm -rf "$work"' EXIT
eval "$conf"

# fig7-aflsc-lab cut to 1 s, its windows inside; 24 samples.
"$bin" show fig7-aflsc-lab |
    sed -e 's/^duration = 12.0/duration = 1.0/' -e 's/^start = 1.0/start = 0.2/' -e 's/^end = 12.0/end = 1.0/' \
        -e 's/^start = 9.0/start = 0.5/' >"$work/base.toml"
cat >"$work/study.toml" <<'TOML'
[sweep]
base = "base.toml"
samples = 12
seed = 3

[[sweep.vary]]
key = "hss1.cylinder.bulk_modulus"
distribution = "uniform"
low = 0.56e9
high = 1.04e9

[[sweep.vary]]
key = "plant.arm.payload"
distribution = "grid"
values = [0.0, 40.0]
TOML

"$bin" sweep "$work/study.toml" --out "$work/whole" --quiet
cd "$work"
HYDROSERVO=$bin "$root/examples/slurm/submit.sh" "$work/study.toml" "$work/cluster" 4 --wait >/dev/null
for f in samples.csv summary.json sweep.json; do
    cmp "$work/whole/$f" "$work/cluster/merged/$f"
done
ls "$work"/cluster/shard-{0,1,2,3}/samples.csv >/dev/null
rows=$(($(wc -l <"$work/cluster/merged/samples.csv") - 1))
[ "$rows" -eq 24 ] || { echo "slurm test: $rows rows, expected 24" >&2; exit 1; }
printf 'slurm test: 4 array tasks and the merge job = the unsharded run, byte for byte (%.1f s)\n' \
    "$(echo "$(date +%s.%N) - $start" | bc)"
