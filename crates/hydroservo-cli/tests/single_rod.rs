//! Single-rod cylinders, lap and PID through the binary: the section 9
//! preset against an independent implementation, the new presets, and the
//! bad inputs each new key can take.

mod common;
use common::*;

/// `t, x_p, v, p_A, p_B` of `single-rod-open-loop` from
/// `scripts/independent/single_rod_open_loop.py`, written from model.md
/// section 9 alone.
const INDEPENDENT: [[f64; 5]; 5] = [
    [0.0, 0.25, 0.0, 5024038.491367256, 5078268.256102066],
    [1.0, 0.286136204448074, 0.00011201333968928907, 5007114.271438569, 5095523.151836764],
    [2.0, 0.25221441014656487, -1.739364129490785e-05, 9514357.506646778, 11706427.642001648],
    [3.0, 0.28879150913209467, 0.00011283060133641029, 5007510.634194298, 5096068.978691935],
    [4.0, 0.2548562664342537, -1.7286878269546316e-05, 9514261.218838915, 11706283.474957937],
];

#[test]
fn single_rod_open_loop_matches_an_independent_implementation() {
    let dir = tempfile::tempdir().unwrap();
    let o = hydroservo(&["run", "--preset", "single-rod-open-loop", "--out", dir.path().to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&dir.path().join("trajectory.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for expected in INDEPENDENT {
        let row = &rows[(expected[0] * 1000.0).round() as usize];
        assert_eq!(row[col("t")], expected[0]);
        for (j, name) in ["x1", "v1", "pA1", "pB1"].iter().enumerate() {
            let (got, want) = (row[col(name)], expected[j + 1]);
            // Positions and pressures to 1e-10 relative; the velocity, near a
            // reversal, to 1e-12 m/s.
            let tol = if *name == "v1" { 1e-12 } else { 1e-10 * want.abs() };
            assert!((got - want).abs() <= tol, "{name} at t = {}: {got} vs {want}", expected[0]);
        }
    }
    let resolved = std::fs::read_to_string(dir.path().join("scenario.toml")).unwrap();
    assert!(resolved.contains("bore_diameter = 0.063") && resolved.contains("rod_diameter = 0.036"));
}

/// FLSC tracks its reference within 0.5 mm RMS once settled; the PI axis
/// stays within 1 % of its 400 mm step (4 mm) from 2.5 s after it.
#[test]
fn single_rod_closed_loop_presets_track() {
    let dir = tempfile::tempdir().unwrap();
    for (preset, window, stat, max_mm) in [
        ("single-rod-flsc-sim", "settled", "rms_mm", 0.5),
        ("single-rod-pid-step", "after the step", "max_abs_mm", 4.0),
    ] {
        let out = dir.path().join(preset);
        let o = hydroservo(&["run", "--preset", preset, "--out", out.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{preset}: {}", stderr(&o));
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
        let w = m["windows"].as_array().unwrap().iter().find(|w| w["name"] == window).unwrap();
        let value = w["axes"][0][stat].as_f64().unwrap();
        assert!(value > 0.0 && value < max_mm, "{preset}: {stat} {value} over {window}");
    }
}

#[test]
fn bad_single_rod_lap_and_spring_inputs_name_the_key() {
    let cases: &[(&str, &[&str])] = &[
        (
            "[hss1.cylinder]\npiston_area = 2e-3\nbore_diameter = 0.05\nrod_diameter = 0.02\n",
            &["hss1.cylinder.piston_area", "hss1.cylinder.bore_diameter", "one form"],
        ),
        (
            "[hss1.cylinder]\narea_a = 2e-3\nbore_diameter = 0.05\nrod_diameter = 0.02\n",
            &["hss1.cylinder.area_a and area_b", "one form"],
        ),
        (
            "[hss1.cylinder]\narea_a = 1e-3\narea_b = 2e-3\n",
            &["hss1.cylinder.area_b = 0.002", "<= hss1.cylinder.area_a = 0.001"],
        ),
        (
            "[hss1.cylinder]\nbore_diameter = 0.05\nrod_diameter = 0.05\n",
            &["hss1.cylinder.rod_diameter = 0.05", "sqrt(0.99) hss1.cylinder.bore_diameter = 0.05 m"],
        ),
        ("[hss1.cylinder]\nbore_diameter = 0.05\n", &["give both bore_diameter and rod_diameter"]),
        (
            "[hss1.cylinder]\nbore_diameter = -0.05\nrod_diameter = 0.02\n",
            &["hss1.cylinder.bore_diameter = -0.05", "> 0"],
        ),
        ("[hss1.valve]\nlap = 0.5\n", &["hss1.valve.lap = 0.5", "(-0.5, 0.5)"]),
        ("[hss1.valve]\nlap = -0.7\n", &["hss1.valve.lap = -0.7", "(-0.5, 0.5)"]),
        ("[hss1.control]\nkind = \"flsc\"\nmodel.lap = 0.6\n", &["hss1.control.model.lap = 0.6"]),
        (
            "[hss1.control]\nkind = \"flsc\"\nmodel.area_b = 1.0\n",
            &["hss1.control.model.area_b is given without hss1.control.model.area_a"],
        ),
        (
            "[hss1.control]\nkind = \"flsc\"\nmodel.area_a = 0.001\nmodel.area_b = 1.0\n",
            &["hss1.control.model.area_b = 1", "<= hss1.control.model.area_a = 0.001 m^2"],
        ),
        ("[plant]\nkind = \"actuator\"\nspring_stiffness = -1.0\n", &["plant.spring_stiffness = -1", ">= 0"]),
        (
            "[plant]\nkind = \"robot\"\nspring_stiffness = 1.0\n",
            &["plant.spring_stiffness is not a key of plant kind \"robot\""],
        ),
        (
            "[plant]\nkind = \"actuator\"\nspring_stiffness = 1e9\n",
            &["plant.load_force + spring", "the supply can hold"],
        ),
        ("[hss1.reference]\nkind = \"step\"\nfinal = 0.3\n", &["hss1.reference.final = 0.3", "[0, 0.25]"]),
        (
            "[hss1.reference]\nkind = \"step\"\nrise_time = 0.3\n",
            &["hss1.reference.rise_time is not a key of reference kind \"step\""],
        ),
        ("[hss1.reference]\nkind = \"smooth-step\"\nrise_time = 0.0\n", &["hss1.reference.rise_time = 0", "> 0"]),
        ("[hss1.control]\nkind = \"pid\"\nk_p = 4.0\nk_i = -1.0\n", &["hss1.control.k_i = -1", ">= 0"]),
        ("[hss1.control]\nkind = \"pid\"\n", &["hss1.control.k_p is missing"]),
        (
            "[hss1.control]\nkind = \"pid\"\nlambda = 1.0\n",
            &["hss1.control.lambda is not a key of control kind \"pid\""],
        ),
        (
            "[hss1.valve]\ntransition_pressure_bar = 200.0\n",
            &["hss1.valve.transition_pressure_bar = 200", "< p_S - p_T = 119 bar"],
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (i, (text, needles)) in cases.iter().enumerate() {
        let f = dir.path().join(format!("s{i}.toml"));
        std::fs::write(&f, text).unwrap();
        let out = dir.path().join(format!("o{i}"));
        let o = hydroservo(&["run", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        for n in *needles {
            assert!(stderr(&o).contains(n), "{text}: message lacks {n:?}: {}", stderr(&o));
        }
        assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(), "{text} wrote outputs");
    }
}
