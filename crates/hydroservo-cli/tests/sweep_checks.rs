//! A sweep's distributions checked before any sample runs, through the
//! real binary: a range reaching outside its key's allowed range is
//! refused (exit 2) naming the key, the value and the range, rounded
//! values of an integer key included; a key that changes nothing in the
//! scenario is warned of.

mod common;

use std::fs;
use std::path::Path;

use common::{hydroservo_in, stderr};

/// fig7-aflsc-lab cut to 0.2 s, without spool dynamics.
fn write_base(dir: &Path) {
    let text = hydroservo_study::presets::get("fig7-aflsc-lab").unwrap();
    let text = text
        .replace("duration = 12.0", "duration = 0.2")
        .replace("start = 1.0\nend = 12.0", "start = 0.05\nend = 0.2")
        .replace("start = 9.0\nend = 12.0", "start = 0.1\nend = 0.2")
        .replace("spool_dynamics = true", "spool_dynamics = false");
    assert!(text.contains("duration = 0.2") && text.contains("spool_dynamics = false"));
    fs::write(dir.join("base.toml"), text).unwrap();
}

fn sweep(dir: &Path, vary: &str) -> std::process::Output {
    let body = format!("[sweep]\nbase = \"base.toml\"\nsamples = 2\n[[sweep.vary]]\n{vary}\n");
    fs::write(dir.join("s.toml"), body).unwrap();
    let _ = fs::remove_dir_all(dir.join("o"));
    hydroservo_in(dir, &["sweep", "s.toml", "--out", "o", "--quiet"])
}

#[test]
fn a_range_outside_its_keys_range_is_refused_up_front() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    let cases: [(&str, &[&str]); 6] = [
        (
            "key = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = -2.0\nhigh = -1.0",
            &["sweep.vary key plant.arm.payload", "low = -2", "must be in [0, 10000000] kg"],
        ),
        // A range whose midpoint is fine but whose end is not.
        (
            "key = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = -1.0\nhigh = 40.0",
            &["plant.arm.payload = -1", "must be in [0, 10000000] kg"],
        ),
        (
            "key = \"integrator.substeps\"\ndistribution = \"uniform\"\nlow = 0.1\nhigh = 0.4",
            &["integrator.substeps", "low = 0.1 (rounded to 0)", "an integer in [1, 100000]"],
        ),
        (
            "key = \"hss1.cylinder.bulk_modulus\"\ndistribution = \"grid\"\nvalues = [0.7e9, -1.0]",
            &["hss1.cylinder.bulk_modulus", "values[1] = -1", "> 0 Pa"],
        ),
        (
            "key = \"plant.arm.payload\"\ndistribution = \"uniform\"\nlow = -1e308\nhigh = 1e308",
            &["plant.arm.payload", "low = -1e308 and high = 1e308", "overflows"],
        ),
        (
            "key = \"plant.arm.payload\"\ndistribution = \"normal\"\nmean = -5.0\nstd = 1.0",
            &["plant.arm.payload", "centred outside", "mean = -5"],
        ),
    ];
    for (vary, expected) in cases {
        let o = sweep(t.path(), vary);
        assert_eq!(o.status.code(), Some(2), "{vary}: {}", stderr(&o));
        for e in expected {
            assert!(stderr(&o).contains(e), "{vary}: no {e:?} in {}", stderr(&o));
        }
        assert!(!t.path().join("o").exists(), "{vary}: refused, yet an output was written");
    }
}

#[test]
fn a_key_without_effect_is_warned_of() {
    let t = tempfile::tempdir().unwrap();
    write_base(t.path());
    let o = sweep(
        t.path(),
        "key = \"hss1.valve.spool_frequency_hz\"\ndistribution = \"uniform\"\nlow = 50.0\nhigh = 150.0",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: hss1.valve.spool_frequency_hz has no effect on this scenario"),
        "{}",
        stderr(&o)
    );
    // With the spool's dynamics on, it does matter: no warning.
    let text = fs::read_to_string(t.path().join("base.toml")).unwrap();
    fs::write(t.path().join("base.toml"), text.replace("spool_dynamics = false", "spool_dynamics = true")).unwrap();
    let o = sweep(
        t.path(),
        "key = \"hss1.valve.spool_frequency_hz\"\ndistribution = \"uniform\"\nlow = 50.0\nhigh = 150.0",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("no effect"), "{}", stderr(&o));
}
