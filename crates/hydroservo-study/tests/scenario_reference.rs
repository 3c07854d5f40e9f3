//! The scenario reference is what the key declarations write, and every
//! kind a registry lists is one the resolution builds.

use std::path::Path;

use hydroservo_study::scenario::control::CONTROL_KINDS;
use hydroservo_study::scenario::from_text;
use hydroservo_study::scenario::numerics::INTEGRATOR_KINDS;
use hydroservo_study::scenario::plant::PLANT_KINDS;
use hydroservo_study::scenario::reference_page::markdown;
use hydroservo_study::scenario::references::REFERENCE_KINDS;
use hydroservo_study::scenario::sensors::{ESTIMATOR_KINDS, MEASUREMENT_KINDS};
use hydroservo_study::scenario::supply::SUPPLY_KINDS;

/// `docs/scenario-reference.md` as checked in is the page the declarations
/// write today; `UPDATE_SCENARIO_REFERENCE=1` rewrites it.
#[test]
fn the_checked_in_scenario_reference_is_what_the_declarations_write() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-reference.md");
    let page = markdown();
    if std::env::var_os("UPDATE_SCENARIO_REFERENCE").is_some() {
        std::fs::write(&path, &page).unwrap();
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == page,
        "docs/scenario-reference.md is not what the key declarations write: run \
         `cargo run -- scenario-reference > docs/scenario-reference.md` (or this test with UPDATE_SCENARIO_REFERENCE=1)"
    );
}

fn resolves(text: &str) {
    if let Err(e) = from_text(text, "test", "test", Path::new(".")) {
        panic!("{text}\nis refused: {e}");
    }
}

/// Each registered kind, chosen in a scenario with its defaults (and the
/// one key some kinds require), resolves: no kind is listed without a way
/// to build it.
#[test]
fn every_registered_kind_resolves_with_its_defaults() {
    for k in PLANT_KINDS.kinds {
        let axes = match k.name {
            "three-link" => "[axis.shoulder]\n[axis.elbow]\n[axis.wrist]\n",
            "masses" => "[axis.a]\n[axis.b]\n[axis.c]\n",
            _ => "",
        };
        resolves(&format!("[plant]\nkind = \"{}\"\n{axes}", k.name));
    }
    for k in SUPPLY_KINDS.kinds {
        let flow = if k.name == "pump" { "flow_lpm = 20.0\n" } else { "" };
        resolves(&format!("[supply]\nkind = \"{}\"\n{flow}", k.name));
    }
    for k in INTEGRATOR_KINDS.kinds {
        resolves(&format!("[integrator]\nmethod = \"{}\"\n", k.name));
    }
    for k in MEASUREMENT_KINDS.kinds {
        resolves(&format!("[measurement]\nkind = \"{}\"\n", k.name));
    }
    for k in ESTIMATOR_KINDS.kinds {
        resolves(&format!("[measurement]\nkind = \"laboratory\"\nestimator = \"{}\"\n", k.name));
    }
    for k in REFERENCE_KINDS.kinds {
        let control = if k.name == "none" { "[hss1.control]\nkind = \"open-loop\"\n" } else { "" };
        resolves(&format!("[hss1.reference]\nkind = \"{}\"\n{control}", k.name));
    }
    for k in CONTROL_KINDS.kinds {
        let (reference, extra) = match k.name {
            "open-loop" => ("[hss1.reference]\nkind = \"none\"\n", ""),
            "pid" => ("", "k_p = 4.0\n"),
            _ => ("", ""),
        };
        resolves(&format!("{reference}[hss1.control]\nkind = \"{}\"\n{extra}", k.name));
    }
    let csv = std::env::temp_dir().join(format!("hydroservo-signal-{}.csv", std::process::id()));
    std::fs::write(&csv, "t, u\n0, 0\n1, 0.1\n").unwrap();
    let open_loop = hydroservo_study::scenario::control::open_loop::SIGNAL_KINDS;
    for k in open_loop.kinds {
        let file = if k.name == "csv" { format!("file = {:?}\n", csv.display().to_string()) } else { String::new() };
        resolves(&format!(
            "[hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\nsignal = \"{}\"\n{file}",
            k.name
        ));
    }
    let _ = std::fs::remove_file(csv);
}

/// An unknown kind is refused with the registered ones, never taken for a
/// default one.
#[test]
fn an_unknown_kind_is_refused_with_the_registered_ones() {
    for (text, key, listed) in [
        (
            "[hss1.reference]\nkind = \"ramp\"\n",
            "hss1.reference.kind",
            "\"sweep\", \"step\", \"smooth-step\", \"none\"",
        ),
        (
            "[hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\nsignal = \"square\"\n",
            "hss1.control.signal",
            "\"constant\", \"step\", \"sine\", \"chirp\", \"csv\"",
        ),
        (
            "[measurement]\nkind = \"laboratory\"\nestimator = \"luenberger\"\n",
            "measurement.estimator",
            "\"butterworth\", \"kalman\"",
        ),
        ("[integrator]\nmethod = \"euler\"\n", "integrator.method", "\"rk4\", \"dopri5\""),
    ] {
        let e = from_text(text, "test", "test", Path::new(".")).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(listed), "{text}: {e}");
    }
}
