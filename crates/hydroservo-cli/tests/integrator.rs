//! `hydroservo integrator`: the measured errors and the cheapest choice
//! through the binary, and its bad inputs.

mod common;
use common::*;

/// pump-servo-step: its own RK4 with 2 substeps is within 1 um and 0.01 bar
/// and is the cheapest; SSPRK3 and Heun need more evaluations per sample.
/// A tighter target asks for more steps.
#[test]
fn the_cheapest_method_is_named_with_its_errors() {
    let o = hydroservo(&["integrator", "--preset", "pump-servo-step"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(out.contains("target 1 um, 0.01 bar"), "{out}");
    assert!(out.contains("(the scenario's own)"), "{out}");
    assert!(
        out.contains("cheapest within the target: [integrator] method = \"rk4\", substeps = 2 (8 right-hand sides"),
        "{out}"
    );
    let tight = hydroservo(&["integrator", "--preset", "pump-servo-step", "--pressure-bar", "0.0001"]);
    let tight = String::from_utf8_lossy(&tight.stdout).to_string();
    let line = tight.lines().find(|l| l.starts_with("cheapest")).unwrap();
    assert!(!line.contains("substeps = 2 "), "{tight}");
}

#[test]
fn a_target_that_is_not_a_positive_number_is_refused() {
    for (key, value) in [("--position-um", "0"), ("--pressure-bar", "-1"), ("--pressure-bar", "nan")] {
        let o = hydroservo(&["integrator", "--preset", "pump-servo-step", key, value]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("{key} = ")) && stderr(&o).contains("allowed is a number > 0"),
            "{}",
            stderr(&o)
        );
    }
    // An adaptive scenario has no steps of its own to measure; the fixed-step
    // choices are still found for it.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("d.toml");
    std::fs::write(&f, "duration = 0.5\n[integrator]\nmethod = \"dopri5\"\n").unwrap();
    let o = hydroservo(&["integrator", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(!out.contains("the scenario's own") && out.contains("cheapest within the target"), "{out}");
}
