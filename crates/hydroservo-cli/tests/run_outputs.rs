//! `hydroservo run`: the files it writes, the summary it prints, and the
//! resolved scenario that runs again unchanged.

mod common;
use common::*;

#[test]
fn open_loop_sine_writes_complete_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = hydroservo(&["run", "--preset", "open-loop-sine", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("open-loop-sine") && s.contains("4001 samples"), "{s}");

    let (header, rows) = read_csv(&out.join("trajectory.csv"));
    for col in ["t", "x1", "x2", "v1", "v2", "pA1", "pB1", "pA2", "pB2", "u1", "u2"] {
        assert!(header.iter().any(|h| h == col), "missing column {col} in {header:?}");
    }
    assert!(!header.iter().any(|h| h == "e1"), "no reference, no error column");
    assert_eq!(rows.len(), 4001);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // One row per sample at 1 kHz, t from 0 to 4 s; u1 = 0.2 sin(pi t).
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows[0][col("t")], 0.0);
    assert!((rows[4000][col("t")] - 4.0).abs() < 1e-12);
    assert!((rows[500][col("u1")] - 0.2).abs() < 1e-12);
    assert!((rows[0][col("u2")] - 0.2).abs() < 1e-12);
    // Starts at mid stroke, pressures in static balance around (p_S + p_T) / 2.
    assert_eq!(rows[0][col("x1")], 0.125);
    assert_eq!(rows[0][col("x2")], 0.06);
    assert!((rows[0][col("pA1")] + rows[0][col("pB1")] - 121e5).abs() < 1e-6);

    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics["scenario"], "open-loop-sine");
    assert_eq!(metrics["samples"], 4001);
    assert!(metrics["windows"][0]["axes"][0]["rms_m"].is_null());

    // No temporary files are left behind.
    let names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(sorted, ["metrics.json", "scenario.toml", "trajectory.csv"], "{names:?}");
}

#[test]
fn resolved_scenario_reruns_to_the_same_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let o = hydroservo(&["run", "--preset", "linear-sim", "--out", a.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
    let resolved = std::fs::read_to_string(a.join("scenario.toml")).unwrap();
    // Every default is written out.
    for key in
        ["piston_area", "bulk_modulus", "rated_flow_lpm", "phi_deg", "gain_margin", "substeps", "payload", "seed"]
    {
        assert!(resolved.contains(key), "{key} missing from the resolved scenario");
    }
    let o = hydroservo(&["run", a.join("scenario.toml").to_str().unwrap(), "--out", b.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(a.join("trajectory.csv")).unwrap(), std::fs::read(b.join("trajectory.csv")).unwrap());
    assert_eq!(resolved, std::fs::read_to_string(b.join("scenario.toml")).unwrap());
}

/// Defaults given in SI are written in the file's unit in their shortest
/// form that converts back bit for bit: `position_noise_um = 5.0`, not
/// `5.000000000000001`; and the rerun is the same run.
#[test]
fn resolved_defaults_are_short_and_rerun_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("lab.toml"), "duration = 1.0\n[measurement]\nkind = \"laboratory\"\n").unwrap();
    let o = hydroservo_in(dir.path(), &["run", "lab.toml", "--out", "a", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let resolved = std::fs::read_to_string(dir.path().join("a/scenario.toml")).unwrap();
    for line in
        ["position_noise_um = 5.0", "pressure_noise_bar = 0.3", "rated_flow_lpm = 40.0", "supply_pressure_bar = 120.0"]
    {
        assert!(resolved.lines().any(|l| l == line), "{line:?} not in\n{resolved}");
    }
    let o = hydroservo_in(dir.path(), &["run", "a/scenario.toml", "--out", "b", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = |d: &str| std::fs::read(dir.path().join(d).join("trajectory.csv")).unwrap();
    assert!(csv("a") == csv("b"), "the rerun differs");
}

#[test]
fn closed_loop_run_reports_errors_per_window() {
    let dir = tempfile::tempdir().unwrap();
    let o = hydroservo(&["run", "--preset", "linear-sim", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("settled") && s.contains("whole run") && s.contains("linear P"), "{s}");
    let (header, rows) = read_csv(&dir.path().join("trajectory.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    // e = x - x_ref, row by row.
    for r in rows.iter().step_by(997) {
        assert!((r[col("e1")] - (r[col("x1")] - r[col("x1_ref")])).abs() < 1e-15);
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("metrics.json")).unwrap()).unwrap();
    let settled = &m["windows"][1];
    assert_eq!(settled["name"], "settled");
    let rms = settled["axes"][0]["rms_m"].as_f64().unwrap();
    // Linear P with velocity feed-forward on the 3 s sweep, ideal sensors:
    // 2.673 mm now, deterministic; +-25 % catches a lost term in the law or
    // the plant (a factor of 2 in the gain halves or doubles it).
    assert!((rms / 2.673e-3 - 1.0).abs() < 0.25, "{rms}");
    assert_eq!(m["axes"][0]["derived"][0]["name"], "K_p");
}

#[test]
fn csv_input_signal_drives_the_valve() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("u.csv"), "t,u\n0,0\n0.5,0.3\n1.0,-0.3\n").unwrap();
    let scenario = r#"
duration = 1.0
sample_rate = 1000.0
[plant]
kind = "actuator"
[hss1.reference]
kind = "none"
[hss1.control]
kind = "open-loop"
signal = "csv"
file = "u.csv"
"#;
    std::fs::write(dir.path().join("csv.toml"), scenario).unwrap();
    let o = hydroservo_in(dir.path(), &["run", "csv.toml", "--out", "out", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&dir.path().join("out/trajectory.csv"));
    assert_eq!(header[..6], ["t", "x1", "v1", "pA1", "pB1", "u1"]);
    assert!((rows[250][5] - 0.15).abs() < 1e-12);
    assert!((rows[750][5] - 0.0).abs() < 1e-12);
    assert!((rows[1000][5] + 0.3).abs() < 1e-12);
    // The resolved scenario names the signal absolutely: saved elsewhere, it
    // reruns to the same trajectory.
    let elsewhere = tempfile::tempdir().unwrap();
    std::fs::copy(dir.path().join("out/scenario.toml"), elsewhere.path().join("again.toml")).unwrap();
    let o = hydroservo_in(elsewhere.path(), &["run", "again.toml", "--out", "out", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(dir.path().join("out/trajectory.csv")).unwrap(),
        std::fs::read(elsewhere.path().join("out/trajectory.csv")).unwrap()
    );
}

#[test]
fn list_and_show_print_presets_that_run_unchanged() {
    let o = hydroservo(&["list"]);
    assert!(o.status.success());
    let text = stdout(&o);
    // The scenarios, up to the blank line before the sweeps.
    let (scenarios, sweeps) = text.split_once("\n\n").expect("a blank line before the sweeps");
    let names: Vec<String> = scenarios.lines().map(|l| l.split_whitespace().next().unwrap().to_string()).collect();
    assert!(names.contains(&"open-loop-sine".to_string()), "{names:?}");
    let mut sweeps = sweeps.lines();
    assert_eq!(sweeps.next(), Some("Built-in sweeps (hydroservo sweep --preset NAME):"));
    let sweep_names: Vec<&str> = sweeps.map(|l| l.split_whitespace().next().unwrap()).collect();
    assert_eq!(sweep_names, ["fig7-robustness"]);
    assert!(stdout(&hydroservo(&["show", "fig7-robustness"])).contains("[sweep]"));
    let dir = tempfile::tempdir().unwrap();
    for name in &names {
        let shown = hydroservo(&["show", name]);
        assert!(shown.status.success());
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, shown.stdout).unwrap();
        let out = dir.path().join(name);
        let o = hydroservo(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        // The file runs exactly like the preset.
        let out_p = dir.path().join(format!("{name}-preset"));
        let o = hydroservo(&["run", "--preset", name, "--out", out_p.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success());
        assert_eq!(
            std::fs::read(out.join("trajectory.csv")).unwrap(),
            std::fs::read(out_p.join("trajectory.csv")).unwrap(),
            "{name}"
        );
    }
}
