//! Messages that say what the user needs and no more, through the real
//! binary: shards of different splits told apart, a TOML error's line cut
//! to a readable width, a Kalman design that cannot settle refused before
//! anything is written, a default named as a default, and big integers
//! echoed as written.

mod common;

use std::fs;
use std::path::Path;

use common::{hydroservo_in, stderr};

fn actuator(extra: &str) -> String {
    format!(
        "duration = 0.2\n[plant]\nkind = \"actuator\"\n{extra}\n[hss1.reference]\nkind = \"none\"\n\
         [hss1.control]\nkind = \"open-loop\"\n"
    )
}

fn run(dir: &Path, text: &str) -> std::process::Output {
    fs::write(dir.join("s.toml"), text).unwrap();
    hydroservo_in(dir, &["run", "s.toml", "--out", "o", "--quiet"])
}

#[test]
fn shards_of_different_splits_are_told_apart() {
    let t = tempfile::tempdir().unwrap();
    fs::write(t.path().join("base.toml"), actuator("")).unwrap();
    let sweep = "[sweep]\nbase = \"base.toml\"\nsamples = 6\n[[sweep.vary]]\nkey = \"plant.mass\"\n\
                 distribution = \"uniform\"\nlow = 200.0\nhigh = 400.0\n";
    fs::write(t.path().join("s.toml"), sweep).unwrap();
    for (shard, out) in [("0/2", "a"), ("1/3", "b")] {
        let o = hydroservo_in(t.path(), &["sweep", "s.toml", "--shard", shard, "--out", out, "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let o = hydroservo_in(t.path(), &["sweep-merge", "a", "b", "--out", "m"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("shard 1/3 against 0/2 of sweep s: 3 shards against 2"), "{}", stderr(&o));
}

#[test]
fn a_toml_error_on_a_long_line_shows_a_readable_cut_of_it() {
    let t = tempfile::tempdir().unwrap();
    let text = format!("description = \"{}\"x\nduration = 1.0\n", "a".repeat(1 << 20));
    let o = run(t.path(), &text);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("TOML parse error at line 1, column 1048593"), "{}", &err[..err.len().min(400)]);
    assert!(err.len() < 1000, "{} bytes of message", err.len());
    assert!(err.contains("…aaaa") && err.contains("\"x"), "{err}");
    assert!(err.lines().all(|l| l.chars().count() <= 130), "{err}");
}

#[test]
fn a_kalman_filter_that_cannot_settle_is_refused_at_load() {
    let t = tempfile::tempdir().unwrap();
    let preset = hydroservo_study::presets::get("fig7-aflsc-lab-kalman").unwrap();
    assert!(preset.contains("process_noise = 300.0"));
    let o = run(t.path(), &preset.replace("process_noise = 300.0", "process_noise = 1e-30"));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("measurement.process_noise = 1e-30"), "{}", stderr(&o));
    assert!(!t.path().join("o").exists(), "refused, yet --out was created");
}

#[test]
fn a_value_that_came_from_a_default_is_named_as_one() {
    let t = tempfile::tempdir().unwrap();
    let o = run(t.path(), &actuator("supply_pressure_bar = 1.5"));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("hss1.valve.transition_pressure_bar = 1 (the default): must be < p_S - p_T = 0.5 bar"),
        "{}",
        stderr(&o)
    );
    let o = run(t.path(), &actuator("supply_pressure_bar = 0.5"));
    assert!(stderr(&o).contains("> plant.tank_pressure_bar = 1 bar (the default)"), "{}", stderr(&o));
}

#[test]
fn big_integers_are_echoed_as_written() {
    let t = tempfile::tempdir().unwrap();
    let o = run(t.path(), &format!("seed = 123456789012345678901\n{}", actuator("")));
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("seed = 123456789012345678901"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("e20"), "{}", stderr(&o));
    fs::write(t.path().join("base.toml"), actuator("")).unwrap();
    fs::write(t.path().join("w.toml"), "[sweep]\nbase = \"base.toml\"\nsamples = 123456789012345678901\n").unwrap();
    let o = hydroservo_in(t.path(), &["sweep", "w.toml", "--out", "w"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("samples = 123456789012345678901"), "{}", stderr(&o));
}
