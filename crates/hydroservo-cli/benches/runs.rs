//! Whole runs, from the built-in presets: the simulator end to end (plant,
//! sensors, controllers, logging), without file output.

use criterion::{Criterion, criterion_group, criterion_main};
use hydroservo::sim::integrator::Integrator;
use hydroservo_study::run::{run, run_metrics};
use hydroservo_study::scenario::load_preset;

fn open_loop_sine_12s(c: &mut Criterion) {
    let mut s = load_preset("open-loop-sine").expect("the preset is valid");
    s.config.duration = 12.0;
    let mut g = c.benchmark_group("open-loop-sine 12 s at 1 kHz");
    g.sample_size(20);
    // The preset's own: RK4 with 3 substeps, within 1 um and 0.01 bar.
    g.bench_function("RK4, 3 substeps", |b| b.iter(|| run(&s).expect("runs")));
    s.config.integrator = Integrator::Rk4 { substeps: 10 };
    g.bench_function("RK4, 10 substeps", |b| b.iter(|| run(&s).expect("runs")));
    // At rtol 1e-4 every step spans one sample; positions stay within 0.1 um of RK4.
    s.config.integrator = Integrator::Dopri5 { rtol: 1e-4 };
    g.bench_function("Dopri5, rtol 1e-4", |b| b.iter(|| run(&s).expect("runs")));
    g.finish();
}

fn paper_runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper scenarios, 12 s");
    g.sample_size(10);
    for name in ["fig7-aflsc-lab", "fig3-flsc-sim"] {
        let s = load_preset(name).expect("the preset is valid");
        g.bench_function(name, |b| b.iter(|| run(&s).expect("runs")));
    }
    // fig3's integration before it became Heun with one step per sample.
    let mut s = load_preset("fig3-flsc-sim").expect("the preset is valid");
    s.config.integrator = Integrator::Rk4 { substeps: 2 };
    g.bench_function("fig3-flsc-sim, RK4 with 2 substeps", |b| b.iter(|| run(&s).expect("runs")));
    g.finish();
}

/// pump-servo-step stretched to 30 s at a 1e-4 s step (1 kHz, 10 substeps),
/// metrics only: the simulation per simulated second, by method. Heun at
/// that step is outside 0.01 bar (0.033 bar); SSPRK3, AB3 (14 evaluations
/// per sample against SSPRK3's 30) and RK4 are within. RK4 with 2 substeps
/// (5e-4 s) is the cheapest within the target.
fn pump_servo_30s(c: &mut Criterion) {
    let mut s = load_preset("pump-servo-step").expect("the preset is valid");
    s.config.duration = 30.0;
    for (_, w) in &mut s.windows {
        w.end = 30.0;
    }
    let mut g = c.benchmark_group("pump-servo-step 30 s");
    g.sample_size(20);
    for (name, method) in [
        ("RK4 at 1e-4 s", Integrator::Rk4 { substeps: 10 }),
        ("SSPRK3 at 1e-4 s", Integrator::Ssprk3 { substeps: 10 }),
        ("AB3 at 1e-4 s", Integrator::Ab3 { substeps: 10 }),
        ("Heun at 1e-4 s", Integrator::Heun { substeps: 10 }),
        ("RK4 at 5e-4 s", Integrator::Rk4 { substeps: 2 }),
    ] {
        s.config.integrator = method;
        g.bench_function(name, |b| b.iter(|| run_metrics(&s).expect("runs")));
    }
    g.finish();
}

criterion_group!(benches, open_loop_sine_12s, paper_runs, pump_servo_30s);
criterion_main!(benches);
