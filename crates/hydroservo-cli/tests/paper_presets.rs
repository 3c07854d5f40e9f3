//! The paper's presets: each runs, its errors are of the size model.md
//! section 7 states (a regression guard; `reproduce` checks the claims), lab
//! runs are reproducible by seed, and FLPC is refused in the lab.

mod common;
use common::*;

fn metrics(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap()
}

/// `(rms, max)` in mm of window `window`, axis `axis`.
fn stats(m: &serde_json::Value, window: &str, axis: usize) -> (f64, f64) {
    let w = m["windows"].as_array().unwrap().iter().find(|w| w["name"] == window).unwrap();
    let a = &w["axes"][axis];
    (a["rms_mm"].as_f64().unwrap(), a["max_abs_mm"].as_f64().unwrap())
}

fn run_preset(name: &str, dir: &std::path::Path) -> serde_json::Value {
    let out = dir.join(name);
    let o = hydroservo(&["run", "--preset", name, "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    metrics(&out)
}

/// Settled-window RMS [mm] per axis of the presets as they run now. Every
/// run is deterministic (ideal sensors, or the lab's noise from a fixed
/// seed), so a band of +-25 % around these only moves with a change of the
/// physics, the law or the sensors, not with the solver's rounding: a lost
/// term in a model or a controller changes the error by far more (FLPC's is
/// set by holding `u` over the sample, FLSC's by the neglected pressure
/// dynamics, the lab's by the noise through the filters). FLSC in the lab
/// chatters and drives chambers to the cavitation floor, where the deficit
/// holds them until the oil has refilled it (docs/model.md section 11).
const SETTLED_RMS_MM: [(&str, [f64; 2]); 6] = [
    ("fig2-flpc-sim", [0.00408, 0.00660]),
    ("fig3-flsc-sim", [0.04626, 0.10383]),
    ("fig4-flsc-lab", [16.94325, 20.03219]),
    ("fig6-aflsc-sim", [0.00638, 0.01559]),
    ("fig7-aflsc-lab", [0.35990, 0.29467]),
    ("linear-sim", [2.67329, 1.23958]),
];

#[test]
fn paper_presets_run_with_errors_of_the_stated_size() {
    let dir = tempfile::tempdir().unwrap();
    let fig2 = run_preset("fig2-flpc-sim", dir.path());
    let fig3 = run_preset("fig3-flsc-sim", dir.path());
    let fig4 = run_preset("fig4-flsc-lab", dir.path());
    let fig6 = run_preset("fig6-aflsc-sim", dir.path());
    let fig7 = run_preset("fig7-aflsc-lab", dir.path());
    let lin = run_preset("linear-sim", dir.path());
    for axis in 0..2 {
        // The claims of model.md section 7, with the paper's thresholds.
        assert!(stats(&fig2, "settled", axis).0 <= 0.01, "fig2 rms {:?}", stats(&fig2, "settled", axis));
        assert!(stats(&fig2, "after mass step", axis).1 <= 0.1);
        let fig3_rms = stats(&fig3, "settled", axis).0;
        assert!(fig3_rms <= 0.2, "fig3 rms {fig3_rms}");
        let fig4_rms = stats(&fig4, "settled", axis).0;
        assert!(fig4_rms >= 5.0 * fig3_rms, "fig4 rms {fig4_rms}");
        assert!(stats(&fig7, "last period", axis).1 <= 0.5, "fig7 max {:?}", stats(&fig7, "last period", axis));
        assert!(stats(&fig7, "settled", axis).0 <= fig4_rms / 3.0);
        assert!(stats(&fig6, "settled", axis).0 <= fig3_rms);
        assert!(stats(&lin, "settled", axis).0 >= 5.0 * fig3_rms);
    }
    // The sizes themselves, well inside the claims' thresholds.
    let runs = [&fig2, &fig3, &fig4, &fig6, &fig7, &lin];
    for ((name, expected), m) in SETTLED_RMS_MM.iter().zip(runs) {
        for axis in 0..2 {
            let rms = stats(m, "settled", axis).0;
            assert!(
                (rms / expected[axis] - 1.0).abs() < 0.25,
                "{name} axis {}: rms {rms} mm, was {} mm",
                axis + 1,
                expected[axis]
            );
        }
    }
    // After the 50 kg step FLPC's largest error is 0.062 and 0.076 mm now,
    // against the claim's 0.1 mm; the same +-25 % band.
    for (axis, was) in [0.06193, 0.07572].into_iter().enumerate() {
        let max = stats(&fig2, "after mass step", axis).1;
        assert!((max / was - 1.0).abs() < 0.25, "fig2 axis {}: max {max} mm after the step, was {was} mm", axis + 1);
    }
    // The lab runs log what the controller saw and the adaptive estimates.
    let (header, _) = read_csv(&dir.path().join("fig7-aflsc-lab/trajectory.csv"));
    for col in ["x1_meas", "v1_meas", "pA1_meas", "nu1", "a1_1", "a2_1", "a3_1", "a1_2", "a3_2"] {
        assert!(header.iter().any(|h| h == col), "fig7 lacks {col}");
    }
}

#[test]
fn same_seed_same_trajectory_other_seed_other_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let shown = hydroservo(&["show", "fig4-flsc-lab"]);
    let text = String::from_utf8(shown.stdout).unwrap();
    let short = text.replace("duration = 12.0", "duration = 2.0").replace("end = 12.0", "end = 2.0");
    let other = short.replace("seed = 4", "seed = 5");
    assert_ne!(short, other);
    let mut csvs = Vec::new();
    for (i, t) in [&short, &short, &other].iter().enumerate() {
        let f = dir.path().join(format!("s{i}.toml"));
        std::fs::write(&f, t).unwrap();
        let out = dir.path().join(format!("o{i}"));
        let o = hydroservo(&["run", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
        csvs.push(std::fs::read(out.join("trajectory.csv")).unwrap());
    }
    assert_eq!(csvs[0], csvs[1], "the same seed must give identical trajectories");
    assert_ne!(csvs[0], csvs[2], "another seed must give other noise");
}

#[test]
fn flpc_in_the_lab_is_refused_when_loading() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("flpc-lab.toml");
    std::fs::write(&f, "[measurement]\nkind = \"laboratory\"\n[hss1.control]\nkind = \"flpc\"\n").unwrap();
    let out = dir.path().join("out");
    let o = hydroservo(&["run", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("hss1.control.kind = \"flpc\" needs the piston acceleration") && err.contains("\"laboratory\""),
        "{err}"
    );
    assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none());
}

#[test]
fn bad_poles_and_gains_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("[hss1.control]\nkind = \"flsc\"\npoles = [\"10\", \"-20\"]\n", "negative real part"),
        ("[hss1.control]\nkind = \"flsc\"\npoles = [\"-20+20i\", \"-20+20i\"]\n", "conjugate"),
        ("[hss1.control]\nkind = \"flsc\"\npoles = [\"-20\"]\n", "a list of 2 poles"),
        ("[hss1.control]\nkind = \"flpc\"\npoles = [\"-1\", \"-2\"]\n", "a list of 3 poles"),
        ("[hss1.control]\nkind = \"flsc\"\npoles = [\"-2x\", \"-3\"]\n", "a pole written like"),
        ("[hss1.control]\nkind = \"aflsc\"\ngamma = [1.0, 2.0]\n", "hss1.control.gamma"),
        ("[hss1.control]\nkind = \"aflsc\"\nalpha = [1.0, -2.0, 0.0]\n", "hss1.control.alpha = -2"),
        ("[hss1.control]\nkind = \"flsc\"\nlambda = -1e-8\n", "hss1.control.lambda = -0.00000001"),
        (
            "[hss1.control]\nkind = \"flsc\"\ngamma = [1.0, 2.0, 3.0]\n",
            "hss1.control.gamma is not a key of control kind \"flsc\"",
        ),
        ("[hss1.control]\nkind = \"flsc\"\nmodel.mass = 0.0\n", "hss1.control.model.mass = 0"),
        ("sample_rate = 150.0\n[measurement]\nkind = \"laboratory\"\n", "measurement.filter_cutoff_hz = 100"),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let f = dir.path().join(format!("p{i}.toml"));
        std::fs::write(&f, text).unwrap();
        let o = hydroservo(&["run", f.to_str().unwrap(), "--out", dir.path().join(format!("o{i}")).to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{text}: {}", stderr(&o));
    }
}
