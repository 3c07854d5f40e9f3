#!/usr/bin/env bash
# Fuzzes the scenario loader with libFuzzer for a bounded time:
#
#   scripts/fuzz.sh [SECONDS]        (default 60)
#
# The target (fuzz/fuzz_targets/scenario_loader.rs) is built as cargo-fuzz
# builds it without a sanitizer: coverage instrumentation through stable
# rustc flags and `--cfg fuzzing`, so neither cargo-fuzz nor a nightly
# toolchain is needed (`cargo fuzz run scenario_loader -s none` works the
# same where cargo-fuzz is installed). The corpus starts from every preset's
# resolved scenario; a crash, panic, hang (10 s per input) or 2 GB of memory
# stops the run with the input saved under fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}

export CARGO_TARGET_DIR=${FUZZ_TARGET_DIR:-$PWD/target/fuzz}
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing"
# With an explicit --target the flags reach the target's code only, not
# build scripts and proc macros (which would not link without libFuzzer).
host=$(rustc -vV | sed -n 's/^host: //p')
cargo build --release --manifest-path fuzz/Cargo.toml --target "$host" --bin scenario_loader
bin="$CARGO_TARGET_DIR/$host/release/scenario_loader"

corpus=target/fuzz-corpus
seeds=fuzz/seeds
mkdir -p "$corpus" fuzz/artifacts
# Seeds: each preset as shipped and fully resolved (every key written out).
hydroservo=${HYDROSERVO_BIN:-target/release/hydroservo}
rm -rf "$seeds" && mkdir -p "$seeds"
for name in $("$hydroservo" list | awk '{print $1}'); do
  "$hydroservo" show "$name" > "$seeds/$name.toml"
  "$hydroservo" run --preset "$name" --quiet --out "target/fuzz-resolve/$name" >/dev/null 2>&1 || true
  cp "target/fuzz-resolve/$name/scenario.toml" "$seeds/$name.resolved.toml" 2>/dev/null || true
done
"$bin" "$corpus" "$seeds" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix=fuzz/artifacts/ -print_final_stats=1
