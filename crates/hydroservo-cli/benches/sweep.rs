//! `hydroservo sweep`: 1000 samples of fig7-aflsc-lab (12 s each at 1 kHz,
//! laboratory sensors) on every core, and the two parts of one sample:
//! building its scenario (TOML edit, text, parse, resolve, design) and
//! running it.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use hydroservo_study::run::run;
use hydroservo_study::scenario::from_text;
use hydroservo_study::sweep::draw::draw;
use hydroservo_study::sweep::plan::{Plan, prepare};
use hydroservo_study::sweep::run_samples;
use hydroservo_study::sweep::sample::{Keep, run_metrics};

const SWEEP: &str = r#"
[sweep]
base = "fig7-aflsc-lab"
samples = 1000
seed = 1

[[sweep.vary]]
key = "plant.arm.payload"
distribution = "uniform"
low = 10.0
high = 30.0

[[sweep.vary]]
key = "hss1.cylinder.bulk_modulus"
distribution = "normal"
mean = 0.8e9
std = 0.05e9
"#;

fn plan() -> Plan {
    prepare(SWEEP, "bench", "bench", Path::new(".")).expect("the sweep is valid")
}

fn one_sample(c: &mut Criterion) {
    let plan = plan();
    let mut g = c.benchmark_group("one sample of fig7-aflsc-lab");
    g.bench_function("build the scenario", |b| {
        b.iter(|| {
            let text = plan.sample_text(&draw(&plan.spec, 7)).expect("sets");
            from_text(&text, "sample 7", &plan.base_name, &plan.base_dir).expect("valid")
        })
    });
    let text = plan.sample_text(&draw(&plan.spec, 7)).expect("sets");
    let s = from_text(&text, "sample 7", &plan.base_name, &plan.base_dir).expect("valid");
    g.sample_size(20);
    g.bench_function("run it, metrics only", |b| b.iter(|| run_metrics(&plan, &s).expect("runs")));
    g.bench_function("run it, metrics and columns (run::run)", |b| b.iter(|| run(&s).expect("runs")));
    g.finish();
}

fn thousand_samples(c: &mut Criterion) {
    let plan = plan();
    let out = std::env::temp_dir();
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("1000 samples of fig7-aflsc-lab, all cores", |b| {
        b.iter(|| {
            run_samples(&plan, 0, 1000, None, Keep::None, &out, &hydroservo_study::progress::Silent)
                .map_err(|_| "failed")
                .expect("runs")
        })
    });
    g.finish();
}

criterion_group!(benches, one_sample, thousand_samples);
criterion_main!(benches);
