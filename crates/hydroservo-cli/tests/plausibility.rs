//! Physically implausible inputs refused with the key, the value and the
//! allowed range, through the real binary: a cylinder's areas given by
//! halves, a nanometre stroke, a rod as thick as the bore, a mass of a
//! planet.

mod common;

use std::fs;

use common::{hydroservo_in, stderr};

/// The single-rod actuator with `cylinder` in place of its cylinder keys.
fn actuator(cylinder: &str, plant: &str) -> String {
    format!(
        "duration = 0.2\n[plant]\nkind = \"actuator\"\n{plant}\n[hss1.cylinder]\n{cylinder}\n\
         [hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\n"
    )
}

#[test]
fn implausible_geometry_and_masses_are_refused_naming_key_value_and_range() {
    let t = tempfile::tempdir().unwrap();
    let cases: [(String, &[&str]); 6] = [
        (
            actuator("area_a = 0.002", ""),
            &["hss1.cylinder.area_a is given without hss1.cylinder.area_b", "area_b = 0.0012"],
        ),
        (
            actuator("area_b = 0.001", ""),
            &["hss1.cylinder.area_b is given without hss1.cylinder.area_a", "piston_area"],
        ),
        (actuator("stroke = 1e-9", ""), &["hss1.cylinder.stroke = ", "must be in [0.001, 100] m"]),
        (
            actuator("area_a = 0.002\narea_b = 1e-9", ""),
            &["hss1.cylinder.area_b = ", "1 % of hss1.cylinder.area_a = 0.002 m^2"],
        ),
        (
            actuator("bore_diameter = 0.05\nrod_diameter = 0.0499999", ""),
            &["hss1.cylinder.rod_diameter = 0.0499999", "at least 1 % of the bore's area"],
        ),
        (actuator("", "mass = 1e295"), &["plant.mass = 1e295", "must be in (0, 10000000] kg"]),
    ];
    for (k, (text, expected)) in cases.iter().enumerate() {
        let name = format!("c{k}.toml");
        fs::write(t.path().join(&name), text).unwrap();
        let o = hydroservo_in(t.path(), &["run", &name, "--out", "o", "--quiet"]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        for e in *expected {
            assert!(stderr(&o).contains(e), "{text}: no {e:?} in {}", stderr(&o));
        }
    }
    // The robot's payload as well, and both areas together run.
    let robot = hydroservo_study::presets::get("fig7-aflsc-lab")
        .unwrap()
        .replace("[plant]", "[plant.arm]\npayload = 1e295\n[plant]");
    fs::write(t.path().join("robot.toml"), robot).unwrap();
    let o = hydroservo_in(t.path(), &["run", "robot.toml", "--out", "o", "--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("plant.arm.payload = 1e295: must be in [0, 10000000] kg"), "{}", stderr(&o));
    fs::write(t.path().join("both.toml"), actuator("area_a = 0.002\narea_b = 0.0012", "")).unwrap();
    let o = hydroservo_in(t.path(), &["run", "both.toml", "--out", "o", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}
