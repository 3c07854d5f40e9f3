//! What writing costs: the open-loop sine preset simulated in process
//! (metrics only), streamed to CSV in memory, and the whole `hydroservo run`
//! process (start-up, scenario, simulation, CSV on a second thread, the
//! three files renamed into place). Then the ratio the README states: the
//! whole process against the in-process simulation, measured in turns
//! (one of each, 200 times) so that both see the same machine; and beside
//! it the same process writing two rows (`record_every = 4000`), which is
//! what the process costs when writing costs nothing.

use std::ffi::OsStr;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use hydroservo_study::run::{run_metrics, run_to_csv};
use hydroservo_study::scenario::load_preset;

/// The scenario arguments of the preset run.
const PRESET_ARGS: [&str; 2] = ["--preset", "open-loop-sine"];

/// One whole `hydroservo run SCENARIO --quiet --out OUT` process, which must succeed.
fn hydroservo_run(scenario: &[&OsStr], out: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_hydroservo"))
        .arg("run")
        .args(scenario)
        .args(["--quiet", "--out"])
        .arg(out)
        .status()
        .expect("the binary runs");
    assert!(status.success());
}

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
        b.iter(|| hydroservo_run(&PRESET_ARGS.map(OsStr::new), &out))
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&out);
}

/// The whole process against the simulation in process, in turns: writing
/// every row, and writing two.
fn whole_process_ratio() {
    let s = load_preset("open-loop-sine").expect("the preset is valid");
    let dir = std::env::temp_dir().join(format!("hydroservo-bench-ratio-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    // The same scenario, writing its first and last sample only.
    let preset = hydroservo_study::presets::get("open-loop-sine").expect("the preset exists");
    let two_rows = preset.replacen("sample_rate = 1000.0\n", "sample_rate = 1000.0\nrecord_every = 4000\n", 1);
    assert_ne!(two_rows, preset, "the preset's sample rate line moved");
    let two_rows_file = dir.join("two-rows.toml");
    std::fs::write(&two_rows_file, two_rows).expect("the scenario is written");
    let whole = |scenario: &[&OsStr], out: &str| {
        let t = Instant::now();
        hydroservo_run(scenario, &dir.join(out));
        t.elapsed()
    };
    let rounds = 200;
    let [mut sim, mut all_rows, mut two] = std::array::from_fn(|_| Vec::with_capacity(rounds));
    for _ in 0..rounds {
        let t = Instant::now();
        std::hint::black_box(run_metrics(&s).expect("runs"));
        sim.push(t.elapsed());
        all_rows.push(whole(&PRESET_ARGS.map(OsStr::new), "all"));
        two.push(whole(&[two_rows_file.as_os_str()], "two"));
    }
    let lines =
        |out: &str| std::fs::read_to_string(dir.join(out).join("trajectory.csv")).expect("written").lines().count();
    assert_eq!((lines("all"), lines("two")), (4002, 3), "a header and 4001 rows, a header and two");
    let _ = std::fs::remove_dir_all(&dir);
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let stats = |v: &mut Vec<Duration>| {
        v.sort();
        [ms(v[0]), ms(v[v.len() / 4]), ms(v[v.len() / 2])]
    };
    let sim = stats(&mut sim);
    println!("open-loop-sine, {rounds} turns of each: best / first quartile / median");
    println!("  simulation in process:        {:.2} / {:.2} / {:.2} ms", sim[0], sim[1], sim[2]);
    for (name, v) in [("whole process, 4001 rows:", &mut all_rows), ("whole process, 2 rows:   ", &mut two)] {
        let w = stats(v);
        println!("  {name}     {:.2} / {:.2} / {:.2} ms", w[0], w[1], w[2]);
        println!("    ratio to the simulation:    {:.2} / {:.2} / {:.2}", w[0] / sim[0], w[1] / sim[1], w[2] / sim[2]);
    }
}

criterion_group!(benches, open_loop_sine_output);

fn main() {
    benches();
    whole_process_ratio();
    Criterion::default().configure_from_args().final_summary();
}
