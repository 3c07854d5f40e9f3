//! The synthetic identification experiment of docs/identify.md: a log of
//! the "true" rig (its run, read by its laboratory sensors, or exactly
//! with `--exact`), fitted from a base scenario's guesses; prints each
//! estimate against the truth.
//!
//! cargo run --release -p hydroservo-study --example identify_experiment -- \
//!     TRUTH.toml BASE.toml KEY[,KEY...] [--exact] [--seed N] [--log OUT.csv] [--validate-seed N]

use std::path::PathBuf;

use hydroservo_study::csv::csv_bytes;
use hydroservo_study::identify::{self, Request, synthetic};
use hydroservo_study::progress::Silent;
use hydroservo_study::scenario::{self, lookup::declared_key};
use hydroservo_study::sweep::draw::get_key;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [truth, base, keys, rest @ ..] = args.as_slice() else {
        anyhow::bail!(
            "usage: TRUTH.toml BASE.toml KEY[,KEY...] [--exact] [--seed N] [--log OUT.csv] [--validate-seed N]"
        );
    };
    let flag = |name: &str| rest.iter().position(|a| a == name).and_then(|i| rest.get(i + 1)).cloned();
    let exact = rest.iter().any(|a| a == "--exact");
    let seed: u64 = flag("--seed").map_or(Ok(1), |s| s.parse())?;
    let dir = tempfile_dir()?;
    let log_path = flag("--log").map_or_else(|| dir.join("log.csv"), PathBuf::from);
    let truth_s = scenario::load_file(truth.as_ref())?;
    if exact {
        // The run's own trajectory.csv, every signal exact, is the log.
        let mut ideal = truth_s.clone();
        ideal.sensors = hydroservo::sensing::SensorModel::Ideal;
        std::fs::write(&log_path, csv_bytes(&hydroservo_study::run::run(&ideal)?.table)?)?;
    } else {
        std::fs::write(&log_path, csv_bytes(&synthetic::lab_log(&truth_s, seed)?)?)?;
    }
    let validate = match flag("--validate-seed") {
        Some(v) => {
            let p = dir.join("held-out.csv");
            std::fs::write(&p, csv_bytes(&synthetic::lab_log(&truth_s, v.parse()?)?)?)?;
            Some(p)
        }
        None => None,
    };
    let mut request = Request {
        base: PathBuf::from(base),
        data: vec![log_path],
        fit: vec![keys.clone()],
        validate,
        ..Request::default()
    };
    if exact {
        request.position_sigma = Some(1e-6);
        request.pressure_sigma = Some(1e4);
        request.start_half_width = Some(0);
    }
    let out = identify::identify(&request, &Silent).map_err(|e| anyhow::anyhow!("{e}"))?;
    let r = &out.result;
    println!(
        "{:<36} {:>12} {:>14} {:>14} {:>10} {:>28} {:>6}",
        "key", "initial", "estimate", "truth", "error", "95 % interval", "inside"
    );
    for p in &r.parameters {
        let t = match get_key(&truth_s.resolved, &p.key) {
            Some(toml::Value::Float(x)) => *x,
            _ => f64::NAN,
        };
        let unit = declared_key(&truth_s.resolved, &p.key).map_or("", |k| k.unit.0);
        println!(
            "{:<36} {:>12.6e} {:>14.8e} {:>14.6e} {:>+10.3e} [{:>12.6e}, {:>12.6e}] {:>6} {unit}",
            p.key,
            p.initial,
            p.estimate,
            t,
            p.estimate / t - 1.0,
            p.ci95_low,
            p.ci95_high,
            p.ci95_low <= t && t <= p.ci95_high
        );
    }
    println!(
        "segments {} x {} s, iterations {}, evaluations {}, converged {}, s^2 {:.4}, wall {:.2} s",
        r.segments, r.segment_s, r.iterations, r.evaluations, r.converged, r.residual_variance, r.wall_time_s
    );
    for s in &r.signals {
        println!("  rms {:<5} initial {:.4e} fitted {:.4e} {}", s.signal, s.rms_initial, s.rms_fitted, s.unit);
    }
    if let Some(v) = &r.validation {
        for s in &v.signals {
            println!(
                "  held-out rms {:<5} initial {:.4e} fitted {:.4e} {}",
                s.signal, s.rms_initial, s.rms_fitted, s.unit
            );
        }
    }
    for f in &r.not_identifiable {
        println!("  not identifiable: {}: {}", f.key, f.reason);
    }
    Ok(())
}

fn tempfile_dir() -> anyhow::Result<PathBuf> {
    let d = std::env::temp_dir().join(format!("hydroservo-identify-{}", std::process::id()));
    std::fs::create_dir_all(&d)?;
    Ok(d)
}
