//! The worked example of the README's "Model your own drive" runs as the
//! README says: exit 0, no warning, the numbers it quotes, the valve never
//! saturated; and its sweep file is accepted.

mod common;
use common::*;

fn example(name: &str) -> String {
    format!("{}/../../examples/own-drive/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_own_drive_example_runs_as_the_readme_says() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = hydroservo(&["run", &example("drive.toml"), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let stat = |w: usize, s: &str| m["windows"][w]["axes"][0][s].as_f64().unwrap();
    // The README's table: whole run, move, standstill [mm].
    for (w, rms, max) in [(0, 0.9998, 2.9416), (1, 1.9601, 2.9416), (2, 0.0066, 0.0082)] {
        assert!((stat(w, "rms_mm") - rms).abs() < 1e-4, "window {w}: RMS {}", stat(w, "rms_mm"));
        assert!((stat(w, "max_abs_mm") - max).abs() < 1e-4, "window {w}: max {}", stat(w, "max_abs_mm"));
    }
    assert_eq!(m["axes"][0]["valve_saturated_fraction"].as_f64(), Some(0.0));
    let analysis = dir.path().join("a");
    let o = hydroservo(&["analyze", &example("drive.toml"), "--out", analysis.to_str().unwrap()]);
    assert!(o.status.success() && !stdout(&o).contains("warning"), "{}{}", stdout(&o), stderr(&o));
    let spread = dir.path().join("s");
    let o =
        hydroservo(&["sweep", &example("drive-spread.toml"), "--shard", "0/200", "--out", spread.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}
