#!/usr/bin/env bash
# Mutation testing of the library with cargo-mutants: each mutant of the
# chosen source files is built and the library's own tests (unit and
# integration, `-p hydroservo`) are run against it. Too long for every CI run.
#
#   scripts/mutants.sh                 every file of crates/hydroservo/src, one job
#   scripts/mutants.sh --list          only list the mutants
#   MUTANTS_FILES="sim/metrics.rs" scripts/mutants.sh
#
# Needs `cargo install cargo-mutants --locked`. Results go to
# ${MUTANTS_OUT:-target/mutants}/mutants.out (caught.txt, missed.txt, ...).
set -euo pipefail
cd "$(dirname "$0")/.."

# MUTANTS_FILES: paths under crates/hydroservo/src; unset, the whole crate.
args=(--file 'crates/hydroservo/src/**/*.rs')
if [ -n "${MUTANTS_FILES:-}" ]; then
    args=()
    for f in $MUTANTS_FILES; do
        args+=(--file "crates/hydroservo/src/$f")
    done
fi

exec cargo mutants \
    --package hydroservo --test-package hydroservo \
    "${args[@]}" \
    --jobs "${MUTANTS_JOBS:-1}" \
    --timeout "${MUTANTS_TIMEOUT:-120}" \
    --output "${MUTANTS_OUT:-target/mutants}" \
    "$@"
