//! `hydroservo identify` through the binary: a run's own trajectory.csv
//! is a log, the three outputs come together and `fitted.toml` runs; bad
//! keys, bounds and logs are refused with exit code 2, naming what is
//! wrong, and nothing is written.

mod common;
use common::*;

use std::path::Path;

/// An open-loop 0.6 s run of the reference robot, the truth of these tests.
const TRUTH: &str = r#"
duration = 0.6
sample_rate = 1000.0
[integrator]
method = "rk4"
substeps = 4
[plant]
kind = "robot"
[hss1]
initial_position = 0.125
[hss1.reference]
kind = "none"
[hss1.control]
kind = "open-loop"
signal = "chirp"
amplitude = 0.3
f0 = 1.0
f1 = 8.0
[hss2]
initial_position = 0.06
[hss2.reference]
kind = "none"
[hss2.control]
kind = "open-loop"
signal = "sine"
amplitude = 0.2
frequency = 2.0
"#;

/// The truth's run in `dir/run`, and the base: the truth with hss1's rated flow 25 % high.
fn setup(dir: &Path) -> (String, String) {
    std::fs::write(dir.join("truth.toml"), TRUTH).unwrap();
    let o = hydroservo_in(dir, &["run", "truth.toml", "--out", "run", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let base = format!("{TRUTH}\n[hss1.valve]\nrated_flow_lpm = 50.0\n");
    std::fs::write(dir.join("base.toml"), base).unwrap();
    ("base.toml".into(), "run/trajectory.csv".into())
}

#[test]
fn a_runs_log_gives_the_three_files_and_the_truth() {
    let dir = tempfile::tempdir().unwrap();
    let (base, log) = setup(dir.path());
    let o = hydroservo_in(
        dir.path(),
        &["identify", &base, "--data", &log, "--fit", "hss1.valve.rated_flow_lpm", "--out", "id", "--jobs", "2"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("columns not used by the fit, ignored: spool1"), "{}", stderr(&o));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("id/identify.json")).unwrap()).unwrap();
    let p = &json["parameters"][0];
    assert_eq!(p["key"], "hss1.valve.rated_flow_lpm");
    assert_eq!(p["initial"], 50.0);
    let estimate = p["estimate"].as_f64().unwrap();
    assert!((estimate / 40.0 - 1.0).abs() < 1e-8, "{estimate}");
    assert!(json["signals"][0]["rms_fitted"].as_f64().unwrap() < 1e-9);
    let html = std::fs::read_to_string(dir.path().join("id/identify.html")).unwrap();
    assert!(html.contains("hss1.valve.rated_flow_lpm") && html.contains("Measured against simulated"));
    let o = hydroservo_in(dir.path(), &["run", "id/fitted.toml", "--out", "fitted-run", "--quiet"]);
    assert!(o.status.success(), "fitted.toml does not run: {}", stderr(&o));
    let fitted = std::fs::read_to_string(dir.path().join("id/fitted.toml")).unwrap();
    assert!(fitted.contains("rated_flow_lpm = 40.0") || fitted.contains("rated_flow_lpm = 39.99"), "{fitted}");
}

/// Runs `identify` with `fit` on `log` and returns its stderr, asserting
/// exit code 2 and an empty output directory.
fn refused(dir: &Path, log: &str, fit: &str) -> String {
    let o = hydroservo_in(dir, &["identify", "base.toml", "--data", log, "--fit", fit, "--out", "bad"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let bad = dir.join("bad");
    assert!(!bad.exists() || std::fs::read_dir(&bad).unwrap().next().is_none(), "a refused fit wrote outputs");
    stderr(&o)
}

#[test]
fn bad_keys_bounds_and_logs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, log) = setup(dir.path());
    let e = refused(dir.path(), &log, "hss1.valve.nope");
    assert!(e.contains("--fit hss1.valve.nope: no such key"), "{e}");
    let e = refused(dir.path(), &log, "hss1.cylinder.cavitation");
    assert!(e.contains("holds string, not a number"), "{e}");
    let e = refused(dir.path(), &log, "hss1.valve.rated_flow_lpm=60..90");
    assert!(e.contains("bounds are LOW..HIGH") && e.contains("0 < LOW < 50"), "{e}");
    let text = std::fs::read_to_string(dir.path().join(&log)).unwrap();
    let cut: String =
        text.lines().map(|l| l.split_once(',').map_or(l, |(_, rest)| rest)).collect::<Vec<_>>().join("\n");
    std::fs::write(dir.path().join("no-time.csv"), cut).unwrap();
    let e = refused(dir.path(), "no-time.csv", "hss1.valve.rated_flow_lpm");
    assert!(e.contains("log no-time.csv: row 1: no column \"t\""), "{e}");
    let mut rows: Vec<&str> = text.lines().collect();
    // Line 7 repeats line 6: time stands still there.
    rows[6] = rows[5];
    std::fs::write(dir.path().join("repeated.csv"), rows.join("\n")).unwrap();
    let e = refused(dir.path(), "repeated.csv", "hss1.valve.rated_flow_lpm");
    assert!(e.contains("log repeated.csv: row 7, column t") && e.contains("does not rise"), "{e}");
}
