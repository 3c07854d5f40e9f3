//! `hydroservo analyze` through the binary: the linear baseline's design
//! margin, the reference robot's coupled modes, the simulated cross-check,
//! the outputs, and the inputs it refuses.

mod common;
use common::*;

fn analysis(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("analysis.json")).unwrap()).unwrap()
}

#[test]
fn the_linear_baseline_has_its_design_margin_at_mid_stroke() {
    let dir = tempfile::tempdir().unwrap();
    let start = std::time::Instant::now();
    let o = hydroservo(&["analyze", "--preset", "linear-sim", "--out", dir.path().to_str().unwrap()]);
    let elapsed = start.elapsed().as_secs_f64();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("coupled hydraulic modes at mid stroke"), "{}", stdout(&o));
    let a = analysis(dir.path());
    let points = a["operating_points"].as_array().unwrap();
    assert_eq!(points.len(), 10, "mid stroke and 9 across the stroke");
    let mid = &points[0];
    assert_eq!(mid["positions_m"][0], 0.125);
    for ax in mid["axes"].as_array().unwrap() {
        // Designed for a gain margin of 2 in continuous time; the hold at
        // 5 kHz moves it by less than 0.1 %.
        assert!((ax["gain_margin_continuous"].as_f64().unwrap() - 2.0).abs() < 1e-9, "{ax}");
        assert!((ax["gain_margin"].as_f64().unwrap() - 2.0).abs() < 2e-3, "{ax}");
        assert!((ax["gain_margin_db"].as_f64().unwrap() - 6.02).abs() < 0.01);
        let w = ax["natural_frequency_rad_s"].as_f64().unwrap();
        assert!((w - ax["formula_rad_s"].as_f64().unwrap()).abs() < 5e-3 * w);
        assert!((ax["phase_crossover_rad_s"].as_f64().unwrap() - w).abs() < 0.01 * w);
    }
    // Two coupled oscillatory modes of the arm at mid stroke, 20 kg payload.
    let modes = mid["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 2);
    let hz: Vec<f64> = modes.iter().map(|m| m["natural_frequency_hz"].as_f64().unwrap()).collect();
    assert!((20.0..30.0).contains(&hz[0]) && (120.0..190.0).contains(&hz[1]), "{hz:?}");
    // The sine-dwell runs past the slowest mode; up to half of it the
    // 0.02 sine is a small signal, and the plant follows its linearisation.
    let slowest = modes[0]["natural_frequency_rad_s"].as_f64().unwrap();
    for c in a["cross_check"].as_array().unwrap() {
        let points = c["points"].as_array().unwrap();
        assert_eq!(points.len(), 12);
        assert!(points.last().unwrap()["frequency_rad_s"].as_f64().unwrap() > 1.8 * slowest);
        let below: Vec<_> = points.iter().filter(|p| p["frequency_rad_s"].as_f64().unwrap() <= 0.5 * slowest).collect();
        assert_eq!(below.len(), 8);
        for p in below {
            let db = (p["simulated_db"].as_f64().unwrap() - p["linearised_db"].as_f64().unwrap()).abs();
            let deg = (p["simulated_deg"].as_f64().unwrap() - p["linearised_deg"].as_f64().unwrap()).rem_euclid(360.0);
            assert!(db < 1.0 && deg.min(360.0 - deg) < 5.0, "{p}");
        }
    }
    // Designed for 6 dB at mid stroke, the baseline keeps less towards the
    // ends of the stroke: flagged, with the position and the frequency.
    let findings = a["findings"].as_array().unwrap();
    let hss1 = findings.iter().find(|f| f["axis"] == "hss1").expect("hss1's margin is flagged");
    let text = hss1["message"].as_str().unwrap();
    assert_eq!(hss1["level"], "warning");
    assert!(
        text.contains("gain margin 3.51 dB at x_p = 0.2094 m") && text.contains("below the design's 6.02 dB"),
        "{text}"
    );
    assert!(stdout(&o).contains(text), "{}", stdout(&o));
    for f in
        ["analysis.html", "modes.png", "bode-1.png", "bode-2.svg", "stroke.png", "poles.png", "step.png", "dwell.png"]
    {
        assert!(dir.path().join(f).is_file(), "{f}");
    }
    // The debug-profile test binary is slower than a release build (under 1 s).
    assert!(elapsed < 20.0, "{elapsed} s");
}

#[test]
fn feedback_linearising_poles_are_checked_against_the_modes() {
    let dir = tempfile::tempdir().unwrap();
    let o = hydroservo(&[
        "analyze",
        "--preset",
        "fig3-flsc-sim",
        "--positions",
        "3",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = analysis(dir.path());
    let checks = a["design_checks"].as_array().unwrap();
    assert_eq!(checks.len(), 2);
    // Poles -100 +- 40i: |p| = 107.7 rad/s, below the slowest mode (155 rad/s).
    assert!((checks[0]["fastest_pole_rad_s"].as_f64().unwrap() - 107.7).abs() < 0.1);
    assert!(checks[0]["warnings"].as_array().unwrap().is_empty());
    assert!(a["operating_points"][0]["axes"][0]["gain_margin"].is_null());
    // Poles faster than the slowest mode are flagged.
    let f = dir.path().join("fast.toml");
    std::fs::write(&f, "[hss1.control]\nkind = \"flsc\"\npoles = [\"-300+100i\", \"-300-100i\"]\n").unwrap();
    let o = hydroservo(&[
        "analyze",
        f.to_str().unwrap(),
        "--positions",
        "1",
        "--out",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains(
            "warning: hss1.control.poles: a pole at |p| = 316.228 rad/s is faster than the slowest hydraulic mode"
        ),
        "{}",
        stdout(&o)
    );
}

#[test]
fn analyze_refuses_impossible_operating_points() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = hydroservo(&["analyze", "--preset", "linear-sim", "--positions", "0", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let o = hydroservo(&["analyze", "--preset", "linear-sim", "--at", "0.3,0.06", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--at (hss1) = 0.3") && stderr(&o).contains("[0, 0.25]"), "{}", stderr(&o));
    let o = hydroservo(&["analyze", "--preset", "linear-sim", "--at", "0.1", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("one position per cylinder"));
    // A spring load that the supply holds at mid stroke but not at 95 %.
    let f = dir.path().join("spring.toml");
    std::fs::write(&f, "[plant]\nkind = \"actuator\"\nspring_stiffness = 1.8e5\n[hss1.reference]\nkind = \"none\"\n")
        .unwrap();
    let o = hydroservo(&["analyze", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("the supply can hold"), "{}", stderr(&o));
    assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none());
}
