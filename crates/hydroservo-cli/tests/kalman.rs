//! The Kalman estimator in the laboratory, through the binary: AFLSC to
//! about 0.1 mm where the paper's chain gives 0.5 mm, over five noise
//! seeds; its columns; and the keys that do not belong to it.

mod common;
use common::*;

fn last_period_max_mm(dir: &std::path::Path) -> [f64; 2] {
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    let w = m["windows"].as_array().unwrap().iter().find(|w| w["name"] == "last period").unwrap();
    [0, 1].map(|i| w["axes"][i]["max_abs_mm"].as_f64().unwrap())
}

#[test]
fn aflsc_with_the_kalman_estimator_stays_within_0_15_mm_over_five_seeds() {
    let dir = tempfile::tempdir().unwrap();
    let preset = stdout(&hydroservo(&["show", "fig7-aflsc-lab-kalman"]));
    assert!(preset.contains("seed = 7"));
    for seed in 1..=5 {
        let file = dir.path().join(format!("seed{seed}.toml"));
        std::fs::write(&file, preset.replace("seed = 7", &format!("seed = {seed}"))).unwrap();
        let out = dir.path().join(format!("o{seed}"));
        let o = hydroservo(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let max = last_period_max_mm(&out);
        assert!(max.iter().all(|&m| m <= 0.15), "seed {seed}: last-period max {max:?} mm");
        // The paper's chain gives about 0.5 mm on HSS 1: the filter's lag, not the law.
        assert!(max[0] < 0.3, "seed {seed}: {max:?}");
    }
    let (header, rows) = read_csv(&dir.path().join("o1/trajectory.csv"));
    for col in ["x1_est", "v1_est", "a1_est", "x2_est", "pA1_meas", "pB2_meas"] {
        assert!(header.iter().any(|h| h == col), "lacks {col}: {header:?}");
    }
    assert!(!header.iter().any(|h| h == "x1_meas"));
    // The estimate follows the true position to a few micrometres once settled.
    let (x, xe) = (header.iter().position(|h| h == "x1").unwrap(), header.iter().position(|h| h == "x1_est").unwrap());
    let worst = rows[2000..].iter().map(|r| (r[x] - r[xe]).abs()).fold(0.0, f64::max);
    assert!(worst < 20e-6, "estimate off by {worst:e} m");
}

#[test]
fn flpc_runs_in_the_laboratory_with_the_kalman_estimator() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("flpc.toml");
    std::fs::write(
        &f,
        "duration = 3.0\n[measurement]\nkind = \"laboratory\"\nestimator = \"kalman\"\n[hss1.control]\nkind = \"flpc\"\npoles = [\"-60\", \"-40+30i\", \"-40-30i\"]\n[hss2.control]\nkind = \"flpc\"\npoles = [\"-60\", \"-40+30i\", \"-40-30i\"]\n",
    )
    .unwrap();
    let o = hydroservo(&["run", f.to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn estimator_keys_are_checked() {
    let cases: &[(&str, &str)] = &[
        (
            "[measurement]\nkind = \"laboratory\"\nestimator = \"luenberger\"\n",
            "measurement.estimator = \"luenberger\"",
        ),
        (
            "[measurement]\nkind = \"laboratory\"\nprocess_noise = 300.0\n",
            "measurement.process_noise is not a key of estimator \"butterworth\"",
        ),
        (
            "[measurement]\nkind = \"laboratory\"\nestimator = \"kalman\"\nfilter_cutoff_hz = 100.0\n",
            "measurement.filter_cutoff_hz is not a key of estimator \"kalman\"",
        ),
        (
            "[measurement]\nkind = \"laboratory\"\nestimator = \"kalman\"\nprocess_noise = -1.0\n",
            "measurement.process_noise = -1",
        ),
        (
            "[measurement]\nkind = \"laboratory\"\nestimator = \"kalman\"\nposition_noise_um = 0.0\nposition_resolution_um = 0.0\n",
            "needs a noisy or quantised position",
        ),
        (
            "[measurement]\nkind = \"laboratory\"\npressure_filter_cutoff_hz = 600.0\n",
            "measurement.pressure_filter_cutoff_hz = 600",
        ),
        ("[hss1.control]\nkind = \"aflsc\"\nsigma = [0.0, -1.0, 0.0]\n", "hss1.control.sigma = -1"),
        ("[hss1.control]\nkind = \"aflsc\"\na_min = [0.0, 0.0, 0.0]\n", "give both a_min and a_max"),
        (
            "[hss1.control]\nkind = \"aflsc\"\na_min = [0.0, 2.0, 0.0]\na_max = [1.0, 3.0, 1.0]\n",
            "around the initial estimate a^2(0)",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (i, (text, needle)) in cases.iter().enumerate() {
        let f = dir.path().join(format!("s{i}.toml"));
        std::fs::write(&f, text).unwrap();
        let o = hydroservo(&["run", f.to_str().unwrap(), "--out", dir.path().join(format!("o{i}")).to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{text}: lacks {needle:?}: {}", stderr(&o));
    }
}
