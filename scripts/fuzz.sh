#!/usr/bin/env bash
# Fuzzes the input readers with libFuzzer for a bounded time each:
#
#   scripts/fuzz.sh [SECONDS]        (default 60, for each target)
#
# The targets (fuzz/fuzz_targets/): scenario_loader, any text as a
# scenario; sweep_plan, any text as a sweep file planned on a built-in
# base; signal_csv, any bytes as an open-loop command's CSV file. They
# are built as cargo-fuzz builds them without a sanitizer: coverage
# instrumentation through stable rustc flags and `--cfg fuzzing`, so
# neither cargo-fuzz nor a nightly toolchain is needed (`cargo fuzz run
# scenario_loader -s none` works the same where cargo-fuzz is installed).
# Each corpus starts from seeds: every preset's scenario, shipped and
# fully resolved; the built-in sweep and the sweep files of
# fuzz/seeds-sweep; the CSV files of fuzz/seeds-csv. A crash, panic, hang
# (10 s per input) or 2 GB of memory stops the run with the input saved
# under fuzz/artifacts/.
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
targets=(scenario_loader sweep_plan signal_csv)
cargo build --release --manifest-path fuzz/Cargo.toml --target "$host" "${targets[@]/#/--bin=}"

seeds=fuzz/seeds
mkdir -p fuzz/artifacts
rm -rf "$seeds" && mkdir -p "$seeds/scenario_loader" "$seeds/sweep_plan" "$seeds/signal_csv"
# Scenarios: each preset as shipped and fully resolved (every key written out).
hydroservo=${HYDROSERVO_BIN:-target/release/hydroservo}
# The scenarios: `list` ends them with a blank line, the sweeps follow.
for name in $("$hydroservo" list | awk 'NF == 0 {exit} {print $1}'); do
  "$hydroservo" show "$name" > "$seeds/scenario_loader/$name.toml"
  "$hydroservo" run --preset "$name" --quiet --out "target/fuzz-resolve/$name" >/dev/null 2>&1 || true
  cp "target/fuzz-resolve/$name/scenario.toml" "$seeds/scenario_loader/$name.resolved.toml" 2>/dev/null || true
done
# Sweeps: the built-in one and the checked-in files; CSV signals likewise.
"$hydroservo" show fig7-robustness > "$seeds/sweep_plan/fig7-robustness.toml"
cp fuzz/seeds-sweep/*.toml "$seeds/sweep_plan/"
cp fuzz/seeds-csv/*.csv "$seeds/signal_csv/"

for target in "${targets[@]}"; do
  echo "fuzzing $target for $seconds s"
  corpus=target/fuzz-corpus/$target
  mkdir -p "$corpus"
  "$CARGO_TARGET_DIR/$host/release/$target" "$corpus" "$seeds/$target" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="fuzz/artifacts/$target-" -print_final_stats=1
done
