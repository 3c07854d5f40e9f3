//! What writing costs: the open-loop sine preset simulated in process
//! (metrics only), streamed to CSV in memory, and the whole `hydroservo run`
//! process (start-up, scenario, simulation, CSV on a second thread, the
//! three files renamed into place). Then the ratio the README states: the
//! whole process against the in-process simulation, measured in turns
//! (one of each, 200 times) so that both see the same machine.

use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use hydroservo_cli::run::{run_metrics, run_to_csv};
use hydroservo_cli::scenario::load_preset;

fn open_loop_sine_output(c: &mut Criterion) {
    let s = load_preset("open-loop-sine").expect("the preset is valid");
    let out = std::env::temp_dir().join(format!("hydroservo-bench-output-{}", std::process::id()));
    let mut g = c.benchmark_group("open-loop-sine (4 s at 1 kHz, 4001 rows of 15 columns)");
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

/// The whole process against the simulation in process, in turns.
fn whole_process_ratio() {
    let s = load_preset("open-loop-sine").expect("the preset is valid");
    let out = std::env::temp_dir().join(format!("hydroservo-bench-ratio-{}", std::process::id()));
    let rounds = 200;
    let (mut sim, mut whole) = (Vec::with_capacity(rounds), Vec::with_capacity(rounds));
    for _ in 0..rounds {
        let t = Instant::now();
        std::hint::black_box(run_metrics(&s).expect("runs"));
        sim.push(t.elapsed());
        let t = Instant::now();
        let status = Command::new(env!("CARGO_BIN_EXE_hydroservo"))
            .args(["run", "--preset", "open-loop-sine", "--quiet", "--out"])
            .arg(&out)
            .status()
            .expect("the binary runs");
        whole.push(t.elapsed());
        assert!(status.success());
    }
    let _ = std::fs::remove_dir_all(&out);
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let stats = |v: &mut Vec<Duration>| {
        v.sort();
        (ms(v[0]), ms(v[v.len() / 4]), ms(v[v.len() / 2]))
    };
    let (s_min, s_q1, s_med) = stats(&mut sim);
    let (w_min, w_q1, w_med) = stats(&mut whole);
    println!("open-loop-sine, {rounds} turns of each: best / first quartile / median");
    println!("  simulation in process: {s_min:.2} / {s_q1:.2} / {s_med:.2} ms");
    println!("  whole process:         {w_min:.2} / {w_q1:.2} / {w_med:.2} ms");
    println!("  ratio:                 {:.2} / {:.2} / {:.2}", w_min / s_min, w_q1 / s_q1, w_med / s_med);
}

criterion_group!(benches, open_loop_sine_output);

fn main() {
    benches();
    whole_process_ratio();
    Criterion::default().configure_from_args().final_summary();
}
