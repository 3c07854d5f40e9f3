//! Results that could be silently wrong, through the real binary: metrics
//! that must not depend on how many rows are written, and controller
//! designs whose discrete law is unstable or overflows by construction,
//! which are refused before anything runs.

mod common;

use std::path::Path;

use common::{hydroservo_in, stderr};

fn preset_with(name: &str, edit: impl Fn(String) -> String) -> String {
    edit(hydroservo_study::presets::get(name).unwrap().to_string())
}

/// Every number of `metrics.json` (the windows' statistics, each axis's
/// valve saturation, the counts) comes from every sample, however few
/// rows `record_every` keeps: the files at 1 and at 7 agree on all but
/// the row count and `record_every` itself.
#[test]
fn every_metric_is_computed_from_every_sample_whatever_record_every() {
    let t = tempfile::tempdir().unwrap();
    let mut metrics = Vec::new();
    for every in [1, 7] {
        let text = preset_with("single-rod-pid-step", |s| {
            s.replace("duration = 6.0", &format!("duration = 6.0\nrecord_every = {every}"))
        });
        std::fs::write(t.path().join(format!("e{every}.toml")), text).unwrap();
        let o = hydroservo_in(t.path(), &["run", &format!("e{every}.toml"), "--out", &format!("o{every}"), "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(t.path().join(format!("o{every}/metrics.json"))).unwrap())
                .unwrap();
        metrics.push(json);
    }
    let saturated = metrics[0]["axes"][0]["valve_saturated_fraction"].as_f64().unwrap();
    assert!(saturated > 0.05 && saturated < 0.95, "the step saturates the valve for a while: {saturated}");
    let samples = metrics[0]["samples"].as_u64().unwrap();
    assert_eq!(metrics[0]["rows"], samples);
    assert_eq!(metrics[1]["rows"].as_u64(), Some(samples.div_ceil(7) + 1));
    for m in &mut metrics {
        let m = m.as_object_mut().unwrap();
        m.remove("rows");
        m.remove("record_every");
        m.remove("scenario");
    }
    assert_eq!(metrics[0], metrics[1]);
}

fn refused(dir: &Path, text: &str, expected: &[&str]) {
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let o = hydroservo_in(dir, &["run", "s.toml", "--out", "o"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    for e in expected {
        assert!(stderr(&o).contains(e), "{e:?} in {}", stderr(&o));
    }
    assert!(!dir.join("o").exists(), "nothing is written for a refused design");
}

/// A derivative gain whose term `k_d / (T_f + T)` overflows would make the
/// command infinite at the first movement; the sigma-modification with
/// `sigma T >= 1` overshoots each sample (AFLSC at 1 kHz with sigma = 1e4
/// sent a^2 to 3e179, then NaN). Both are refused up front, naming the key.
#[test]
fn designs_unstable_by_construction_are_refused() {
    let t = tempfile::tempdir().unwrap();
    let pid = preset_with("single-rod-pid-step", |s| s.replace("k_d = 0.0", "k_d = 1e308"));
    assert!(pid.contains("k_d = 1e308"));
    refused(t.path(), &pid, &["hss1.control.k_d = 1e308", "k_d / (derivative_filter + T)", "overflows"]);
    let aflsc = preset_with("fig7-aflsc-lab", |s| {
        s.replacen("kind = \"aflsc\"", "kind = \"aflsc\"\nsigma = [0.0, 1e4, 0.0]", 1)
    });
    refused(t.path(), &aflsc, &["hss1.control.sigma = [0.0, 10000.0, 0.0]", "sigma_2 T = 10 >= 1"]);
    // sigma T just below 1 runs.
    let fine = preset_with("fig7-aflsc-lab", |s| {
        s.replacen("kind = \"aflsc\"", "kind = \"aflsc\"\nsigma = [0.0, 900.0, 0.0]", 1)
    });
    std::fs::write(t.path().join("fine.toml"), fine).unwrap();
    let o = hydroservo_in(t.path(), &["run", "fine.toml", "--out", "fine", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}
