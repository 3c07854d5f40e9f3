//! The checks `analyze` and `run` make of a loop, through the binary, on
//! the shipped single-rod PID axis and variants of it: its margins across
//! the stroke, an unstable gain, an overlapped valve with leakage, an
//! undamped resonance, and `analysis.html` read back against
//! `analysis.json`.

mod common;
use common::*;

fn preset() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../hydroservo-study/presets/single-rod-pid-step.toml");
    std::fs::read_to_string(path).unwrap()
}

/// `single-rod-pid-step` with `edits` (`(old line, new line)`) into `dir/name.toml`.
fn variant(dir: &std::path::Path, name: &str, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let mut text = preset();
    for (old, new) in edits {
        assert!(text.contains(old), "{old} is not in the preset");
        text = text.replace(old, new);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn analysis(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("analysis.json")).unwrap()).unwrap()
}

fn axes(a: &serde_json::Value) -> Vec<serde_json::Value> {
    a["operating_points"].as_array().unwrap().iter().flat_map(|p| p["axes"].as_array().unwrap().clone()).collect()
}

/// The shipped PI axis keeps GM >= 2 and PM >= 45 deg at every analysed
/// position, its closed loop is stable, and its step settles: no finding.
/// Its run settles without a limit cycle: over the last 3 s the piston
/// velocity stays below 1 cm/s and p_A within 1 bar.
#[test]
fn the_shipped_pid_axis_keeps_its_margins_across_the_stroke() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a");
    let o = hydroservo(&["analyze", "--preset", "single-rod-pid-step", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = analysis(&out);
    assert!(a["findings"].as_array().unwrap().is_empty(), "{}", a["findings"]);
    let all = axes(&a);
    let gm = all.iter().map(|ax| ax["gain_margin"].as_f64().unwrap()).fold(f64::INFINITY, f64::min);
    let pm = all.iter().map(|ax| ax["phase_margin_deg"].as_f64().unwrap()).fold(f64::INFINITY, f64::min);
    assert!((2.0..2.2).contains(&gm) && pm >= 45.0, "worst GM {gm}, PM {pm}");
    for ax in &all {
        assert_eq!(ax["stable"], true);
        assert_eq!(ax["verdict"], "ok");
        assert!(ax["closed_loop_spectral_radius"].as_f64().unwrap() < 1.0);
        let step = &ax["step_info"];
        assert!((step["steady_state"].as_f64().unwrap() - 1.0).abs() < 1e-9, "{step}");
        assert!(step["settling_time_s"].as_f64().unwrap() < step["duration_s"].as_f64().unwrap());
    }
    let run = dir.path().join("r");
    let o = hydroservo(&["run", "--preset", "single-rod-pid-step", "--out", run.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("error:"), "{}", stderr(&o));
    let (head, rows) = read_csv(&run.join("trajectory.csv"));
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (t, v, pa) = (col("t"), col("v1"), col("pA1"));
    let settled: Vec<&Vec<f64>> = rows.iter().filter(|r| r[t] >= 3.0).collect();
    let v_max = settled.iter().map(|r| r[v].abs()).fold(0.0, f64::max);
    let (lo, hi) = settled.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| (l.min(r[pa]), h.max(r[pa])));
    assert!(v_max < 0.01 && hi - lo < 1e5, "|v| up to {v_max} m/s, p_A in [{lo}, {hi}] Pa");
}

/// K_p = 400 on the same axis: `analyze` reports the loop unstable as an
/// error naming the position, the margin and its frequency, and `run`
/// says the same before it runs.
#[test]
fn a_gain_of_400_is_reported_unstable_by_analyze_and_run() {
    let dir = tempfile::tempdir().unwrap();
    let file = variant(dir.path(), "k400", &[("k_p = 5.0", "k_p = 400.0")]);
    let out = dir.path().join("a");
    let o = hydroservo(&["analyze", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = analysis(&out);
    let f = &a["findings"][0];
    let text = f["message"].as_str().unwrap();
    assert_eq!(f["level"], "error");
    assert!(
        text.contains("unstable at x_p = 0.25 m") && text.contains("gain margin 0.027") && text.contains("190 rad/s"),
        "{text}"
    );
    assert!(stdout(&o).contains(&format!("error: {text}")), "{}", stdout(&o));
    assert!(axes(&a).iter().all(|ax| ax["stable"] == false && ax["verdict"] == "unstable"));
    // |L| > 1 up to past the resonance: the one gain crossover lies beyond
    // it, where the unwrapped phase is about -275 deg. The phase margin is
    // that wrapped into (-180, 180], about -95 deg: negative, as an
    // unstable loop's must be, not the +265 deg of the unwrapped reading.
    for ax in axes(&a) {
        let (pm, w) = (ax["phase_margin_deg"].as_f64().unwrap(), ax["gain_crossover_rad_s"].as_f64().unwrap());
        assert!(pm > -180.0 && pm < -90.0 && w > ax["natural_frequency_rad_s"].as_f64().unwrap(), "PM {pm} at {w}");
    }
    let run = dir.path().join("r");
    let o = hydroservo(&["run", file.to_str().unwrap(), "--out", run.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("error: {text}")), "{}", stderr(&o));
}

/// An overlapped valve with leakage: the holding command lies on the flow
/// edge beyond the overlap (finite, |u| just above the lap), the loop is
/// linearised there, and the uncompensated dead band is a warning.
#[test]
fn an_overlapped_valve_with_leakage_analyses_on_its_flow_edge() {
    let dir = tempfile::tempdir().unwrap();
    let file = variant(dir.path(), "lap", &[("lap = 0.0", "lap = 0.02")]);
    let out = dir.path().join("a");
    let o = hydroservo(&["analyze", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = analysis(&out);
    for ax in axes(&a) {
        let u = ax["holding_command"].as_f64().unwrap();
        assert!(u.is_finite() && u.abs() > 0.02 && u.abs() < 0.0201, "u = {u}");
        assert!(ax["gain_margin"].as_f64().unwrap().is_finite());
    }
    for c in a["cross_check"].as_array().unwrap() {
        assert!(c["max_error_db"].as_f64().unwrap().is_finite(), "{c}");
    }
    let f = &a["findings"][0];
    assert_eq!(f["level"], "warning");
    assert!(f["message"].as_str().unwrap().contains("hss1.valve.lap = 0.02"), "{f}");
}

/// No friction and no leakage on the overlapped valve: the resonance is
/// undamped, the gain margin is 1 at its frequency (the loop touches the
/// critical point), the error names it, and every phase margin lies in
/// (-180, 180].
#[test]
fn an_undamped_resonance_has_no_margin() {
    let dir = tempfile::tempdir().unwrap();
    let file = variant(
        dir.path(),
        "undamped",
        &[
            ("lap = 0.0", "lap = 0.02"),
            ("leakage = 1.0e-13", "leakage = 0.0"),
            ("viscous_friction = 2000.0", "viscous_friction = 0.0"),
        ],
    );
    let out = dir.path().join("a");
    let o = hydroservo(&["analyze", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = analysis(&out);
    for ax in axes(&a) {
        assert_eq!(ax["gain_margin"].as_f64().unwrap(), 1.0, "{ax}");
        let w = ax["undamped_resonance_rad_s"].as_f64().unwrap();
        assert_eq!(ax["phase_crossover_rad_s"].as_f64().unwrap(), w);
        assert!((w - ax["natural_frequency_rad_s"].as_f64().unwrap()).abs() < 1e-3 * w, "{ax}");
        if let Some(pm) = ax["phase_margin_deg"].as_f64() {
            assert!(pm > -180.0 && pm <= 180.0, "{pm}");
        }
        assert_eq!(ax["verdict"], "undamped");
    }
    assert_eq!(a["findings"][0]["level"], "error");
    assert!(a["findings"][0]["message"].as_str().unwrap().contains("undamped"));
}

/// `analysis.html`'s table read back: every row's margins and frequencies
/// are `analysis.json`'s, to the digits printed.
#[test]
fn the_pages_margins_are_the_jsons() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a");
    let o = hydroservo(&["analyze", "--preset", "linear-sim", "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = analysis(&out);
    let html = std::fs::read_to_string(out.join("analysis.html")).unwrap();
    let table = &html[html.find("id=\"points\"").unwrap()..];
    let body = &table[table.find("<tbody>").unwrap()..table.find("</tbody>").unwrap()];
    let rows: Vec<Vec<String>> = body
        .split("<tr>")
        .skip(1)
        .map(|r| {
            r.split("<td")
                .skip(1)
                .map(|c| {
                    let c = &c[c.find('>').unwrap() + 1..];
                    c[..c.find("</td>").unwrap()].replace("&minus;", "-").replace('\u{2212}', "-")
                })
                .collect()
        })
        .collect();
    let all = axes(&a);
    assert_eq!(rows.len(), all.len());
    // Columns: GM 7, GM dB 8, PM 9, w_gc 10, w_pc 11, bandwidth 12; verdict 14.
    let fields = [
        (7, "gain_margin", 4),
        (8, "gain_margin_db", 3),
        (9, "phase_margin_deg", 3),
        (10, "gain_crossover_rad_s", 4),
        (11, "phase_crossover_rad_s", 4),
        (12, "bandwidth_rad_s", 3),
    ];
    for (row, ax) in rows.iter().zip(&all) {
        assert_eq!(row[0], ax["axis"].as_str().unwrap());
        for (col, key, digits) in fields {
            let page: f64 = row[col].parse().unwrap_or_else(|_| panic!("{key}: {:?}", row[col]));
            let json = ax[key].as_f64().unwrap();
            let tol = 0.51 * 10f64.powi(json.abs().log10().floor() as i32 + 1 - digits);
            assert!((page - json).abs() <= tol, "{key}: page {page}, json {json}");
        }
        assert_eq!(row[14], ax["verdict"].as_str().unwrap());
    }
    // The worst point's margins are marked on the Bode figure, as margin() labels them.
    let svg = std::fs::read_to_string(out.join("bode-1.svg")).unwrap();
    let worst = a["worst_points"][0].as_u64().unwrap() as usize;
    let ax = &a["operating_points"][worst]["axes"][0];
    let gm_db = ax["gain_margin_db"].as_f64().unwrap();
    assert!(
        svg.contains(&format!("GM {gm_db:.2} dB")) || svg.contains(&format!("GM {:.3} dB", gm_db)),
        "GM {gm_db} dB not marked"
    );
}
