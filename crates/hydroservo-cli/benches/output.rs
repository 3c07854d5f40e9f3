//! What writing costs: the open-loop sine preset simulated in process
//! (metrics only), streamed to CSV in memory, and the whole `hydroservo run`
//! process (start-up, scenario, simulation, CSV on a second thread, the
//! three files renamed into place).

use std::process::Command;

use criterion::{Criterion, criterion_group, criterion_main};
use hydroservo_cli::run::{run_metrics, run_to_csv};
use hydroservo_cli::scenario::load_preset;

fn open_loop_sine_output(c: &mut Criterion) {
    let s = load_preset("open-loop-sine").expect("the preset is valid");
    let out = std::env::temp_dir().join(format!("hydroservo-bench-output-{}", std::process::id()));
    let mut g = c.benchmark_group("open-loop-sine (4 s at 1 kHz, 4001 rows of 13 columns)");
    g.sample_size(50);
    g.bench_function("simulation in process (metrics only)", |b| b.iter(|| run_metrics(&s).expect("runs")));
    let mut csv = Vec::with_capacity(1 << 20);
    g.bench_function("simulation streamed to CSV in memory", |b| {
        b.iter(|| {
            csv.clear();
            run_to_csv(&s, &mut csv, "memory").expect("runs")
        })
    });
    g.bench_function("whole process: hydroservo run --preset open-loop-sine", |b| {
        b.iter(|| {
            let status = Command::new(env!("CARGO_BIN_EXE_hydroservo"))
                .args(["run", "--preset", "open-loop-sine", "--quiet", "--out"])
                .arg(&out)
                .status()
                .expect("the binary runs");
            assert!(status.success());
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, open_loop_sine_output);
criterion_main!(benches);
