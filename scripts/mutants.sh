#!/usr/bin/env bash
# Mutation testing of the library with cargo-mutants: each mutant of the
# chosen source files is built and the library's own tests (unit and
# integration, `-p hydroservo`) are run against it. Too long for every CI run.
#
#   scripts/mutants.sh                 the files of docs/testing.md, one job
#   scripts/mutants.sh --list          only list the mutants
#   MUTANTS_FILES="sim/metrics.rs" scripts/mutants.sh
#
# Needs `cargo install cargo-mutants --locked`. Results go to
# ${MUTANTS_OUT:-target/mutants}/mutants.out (caught.txt, missed.txt, ...).
set -euo pipefail
cd "$(dirname "$0")/.."

files=${MUTANTS_FILES:-"control/flpc.rs control/flsc.rs control/aflsc.rs control/linear.rs control/pid.rs control/poles.rs
    plant/valve.rs plant/cylinder.rs plant/actuator.rs plant/friction.rs plant/arm.rs plant/mount.rs
    sensing/mod.rs sensing/filter.rs sensing/kalman.rs sim/metrics.rs
    sim/trajectory.rs sim/closed_loop.rs sim/integrator.rs"}
args=()
for f in $files; do
    args+=(--file "crates/hydroservo/src/$f")
done

exec cargo mutants \
    --package hydroservo --test-package hydroservo \
    "${args[@]}" \
    --jobs "${MUTANTS_JOBS:-1}" \
    --timeout "${MUTANTS_TIMEOUT:-120}" \
    --output "${MUTANTS_OUT:-target/mutants}" \
    "$@"
