//! Plants from parts through the binary: the pump that sags, the
//! three-link arm, FLSC on a measured supply pressure, axes by name, the
//! earlier file form, and the bad inputs of each new key.

mod common;
use common::*;

use std::path::Path;

fn run_preset(name: &str, dir: &Path) -> std::path::PathBuf {
    let out = dir.join(name);
    let o = hydroservo(&["run", "--preset", name, "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    out
}

fn run_file(text: &str, dir: &Path, name: &str) -> std::path::PathBuf {
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join(name);
    let o = hydroservo(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    out
}

fn column(out: &Path, name: &str) -> Vec<f64> {
    let (header, rows) = read_csv(&out.join("trajectory.csv"));
    let j = header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[j]).collect()
}

/// `(rms, max)` in mm of window `window`, axis `axis`.
fn stats(out: &Path, window: &str, axis: usize) -> (f64, f64) {
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let w = m["windows"].as_array().unwrap().iter().find(|w| w["name"] == window).unwrap();
    let a = &w["axes"][axis];
    (a["rms_mm"].as_f64().unwrap(), a["max_abs_mm"].as_f64().unwrap())
}

#[test]
fn the_pump_sags_under_the_step_and_recovers() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_preset("pump-servo-step", dir.path());
    let p_s = column(&out, "pS");
    let (start, end) = (p_s[0], *p_s.last().unwrap());
    let lowest = p_s.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!("p_S from {} bar down to {} bar, {} bar at the end", start / 1e5, lowest / 1e5, end / 1e5);
    assert!(lowest < 0.9 * start, "p_S sagged: {lowest} Pa from {start} Pa");
    assert!((end - start).abs() <= 0.05 * start, "p_S recovered: {end} Pa against {start} Pa");
    // The rest state: the relief passes the whole pump flow, 110 bar.
    assert!((start - 110e5).abs() < 1.0, "{start}");
    // The scenario as resolved runs again to the same bytes.
    let again = dir.path().join("again");
    let o =
        hydroservo(&["run", out.join("scenario.toml").to_str().unwrap(), "--out", again.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(out.join("trajectory.csv")).unwrap(),
        std::fs::read(again.join("trajectory.csv")).unwrap()
    );
}

#[test]
fn the_three_link_arm_tracks_on_every_joint() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_preset("three-link-flsc-sim", dir.path());
    let (header, _) = read_csv(&out.join("trajectory.csv"));
    for name in ["x1", "x2", "x3", "pA3", "e3", "nu3"] {
        assert!(header.iter().any(|h| h == name), "{name} in {header:?}");
    }
    assert!(!header.iter().any(|h| h == "pS"), "a constant supply has no pS column");
    for axis in 0..3 {
        let (rms, _) = stats(&out, "settled", axis);
        eprintln!("three-link axis {}: settled RMS {rms} mm", axis + 1);
        assert!(rms > 0.0 && rms <= 0.5, "axis {}: RMS {rms} mm", axis + 1);
    }
    let metrics = std::fs::read_to_string(out.join("metrics.json")).unwrap();
    assert!(metrics.contains("\"shoulder\"") && metrics.contains("\"wrist\""));
}

/// FLSC on the sagging supply: the law that reads p_S from its sensor
/// tracks the move far better than the one that trusts the nominal 110 bar.
#[test]
fn flsc_on_a_sagging_supply_gains_from_the_measured_pressure() {
    let dir = tempfile::tempdir().unwrap();
    let measured = run_preset("pump-servo-flsc-lab", dir.path());
    let resolved = std::fs::read_to_string(measured.join("scenario.toml")).unwrap();
    assert!(resolved.contains("supply_source = \"measured\""));
    let nominal =
        run_file(&resolved.replace("supply_source = \"measured\"", "supply_source = \"model\""), dir.path(), "nominal");
    let (with_sensor, _) = stats(&measured, "move", 0);
    let (with_constant, _) = stats(&nominal, "move", 0);
    let lowest = column(&measured, "pS").into_iter().fold(f64::INFINITY, f64::min);
    eprintln!(
        "FLSC over the move: RMS {with_sensor} mm with the measured p_S, {with_constant} mm with the nominal; p_S down to {} bar",
        lowest / 1e5
    );
    assert!(lowest < 0.5 * 110e5, "p_S sagged to {lowest} Pa");
    assert!(with_sensor < with_constant / 3.0, "{with_sensor} mm against {with_constant} mm");
    // The sensor's reading is noisy and filtered, not the truth.
    let (p, p_meas) = (column(&measured, "pS"), column(&measured, "pS_meas"));
    assert!(p.iter().zip(&p_meas).any(|(a, b)| (a - b).abs() > 1e3));
}

/// The paper's earlier form (`[hss1]`, `[hss2]`, the supply in `[plant]`)
/// and the named form (`[axis.hss1]`, `[supply]`) are the same scenario.
#[test]
fn named_axes_and_the_earlier_form_run_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let earlier = run_preset("fig3-flsc-sim", dir.path());
    let text = std::fs::read_to_string(earlier.join("scenario.toml")).unwrap();
    let named = text
        .replace("[hss1", "[axis.hss1")
        .replace("[hss2", "[axis.hss2")
        .replace("supply_pressure_bar = 120.0\ntank_pressure_bar = 1.0\n", "")
        .replace("[measurement]", "[supply]\nkind = \"constant\"\nsupply_pressure_bar = 120.0\n\n[measurement]");
    assert!(named.contains("[axis.hss2.control]") && named.contains("[supply]"), "{named}");
    let out = run_file(&named, dir.path(), "named");
    assert_eq!(
        std::fs::read(earlier.join("trajectory.csv")).unwrap(),
        std::fs::read(out.join("trajectory.csv")).unwrap()
    );
    let resolved = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(resolved.contains("[axis.hss1.cylinder]") && resolved.contains("[supply]"), "written in the form given");
}

/// A masses plant of any number of axes: each its own body, the supply shared.
#[test]
fn masses_take_each_axis_its_own_body() {
    let dir = tempfile::tempdir().unwrap();
    let text = "duration = 0.5\n[plant]\nkind = \"masses\"\n\
        [supply]\nkind = \"pump\"\nflow_lpm = 30.0\n\
        [axis.left.load]\nmass = 100.0\n[axis.left.reference]\nkind = \"step\"\n[axis.left.control]\nkind = \"pid\"\nk_p = 10.0\n\
        [axis.mid.load]\nmass = 200.0\nload_force = 1000.0\n[axis.mid.reference]\nkind = \"none\"\n\
        [axis.right.reference]\nkind = \"smooth-step\"\n[axis.right.control]\nkind = \"flsc\"\n\
        [axis.last]\ninitial_velocity = 0.01\n[axis.last.reference]\nkind = \"none\"\n";
    let out = run_file(text, dir.path(), "four");
    let (header, _) = read_csv(&out.join("trajectory.csv"));
    for name in ["x4", "v4", "pA4", "cavB4", "pS", "e1", "e3", "u2"] {
        assert!(header.iter().any(|h| h == name), "{name} in {header:?}");
    }
    let v4 = column(&out, "v4");
    assert!((v4[0] - 0.01).abs() < 1e-15, "the initial velocity: {}", v4[0]);
}

/// Each new key's bad value is refused with the key, the value and the
/// allowed range or form, and nothing is written.
#[test]
fn bad_plant_inputs_name_the_key_and_the_form() {
    let cases: &[(&str, &[&str])] = &[
        (
            "[hss1.cylinder]\nstroke = 0.3\n[axis.a.cylinder]\nstroke = 0.3\n",
            &["[hss1] and [axis.*] both given", "[axis.hss1]"],
        ),
        ("[axis.a]\n[axis.b]\n[axis.c]\n", &["plant.kind = \"robot\" drives 2 axes", "the file gives 3", "[axis.c]"]),
        (
            "[plant]\nkind = \"masses\"\n[axis.a]\n[axis.b]\n[axis.c]\n[axis.d]\n[axis.e]\n",
            &["takes 1 to 4 axes", "gives 5"],
        ),
        ("[plant]\nkind = \"masses\"\n", &["needs its axes", "[axis.NAME]"]),
        ("[plant]\nkind = \"three-link\"\n[hss1]\n", &["write [hss1] as [axis.hss1]"]),
        ("[axis.\"1st\"]\n[axis.b]\n", &["an axis name", "a letter"]),
        (
            "[plant]\nsupply_pressure_bar = 100.0\n[supply]\nkind = \"constant\"\n",
            &["plant.supply_pressure_bar and [supply] both given", "in [supply]"],
        ),
        ("[supply]\nkind = \"pump\"\n", &["supply", "flow_lpm", "displacement_cc and speed_rpm"]),
        ("[supply]\nkind = \"pump\"\nflow_lpm = 10.0\nspeed_rpm = 1500.0\n", &["not both forms or half of one"]),
        ("[supply]\nkind = \"hose\"\n", &["supply.kind", "\"constant\", \"pump\""]),
        (
            "[supply]\nkind = \"pump\"\nflow_lpm = 10.0\ncracking_pressure_bar = 100.0\nfull_flow_pressure_bar = 90.0\n",
            &["supply.full_flow_pressure_bar", "90", "> cracking_pressure_bar = 100 bar"],
        ),
        (
            "[supply]\nkind = \"pump\"\nflow_lpm = 10.0\n[supply.accumulator]\ngas_volume = 1e-3\n",
            &["supply.accumulator.precharge_bar is missing"],
        ),
        ("[hss1.cylinder]\ncavitation = \"vapour\"\n", &["hss1.cylinder.cavitation", "\"deficit\", \"soft\""]),
        ("[hss1.cylinder]\nair_fraction = 0.6\n", &["hss1.cylinder.air_fraction", "0.6", "[0, 0.5)"]),
        ("[hss1]\ninitial_pressure_a_bar = -3.0\n", &["hss1.initial_pressure_a_bar", "-3"]),
        (
            "[hss1.control]\nkind = \"flsc\"\n[hss1.control.model]\nsupply_source = \"guess\"\n",
            &["supply_source", "\"measured\", \"model\""],
        ),
        ("[plant]\nkind = \"masses\"\n[axis.a.mount]\na = 0.2\n", &["axis.a.mount", "the masses plant has no mount"]),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (i, (text, words)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let o = hydroservo(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert!(!o.status.success(), "{text} was accepted");
        let e = stderr(&o);
        for w in *words {
            assert!(e.contains(w), "{text}: {e} lacks {w:?}");
        }
        assert!(!out.join("trajectory.csv").exists(), "{text}: an output was written");
    }
}
