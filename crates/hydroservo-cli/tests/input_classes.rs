//! The classes of bad input, key by key: every numeric key of the resolved
//! presets (each a complete scenario) set in turn to NaN, ±inf, a negative
//! number, zero, a huge and a tiny one, a string and a table. The loader
//! must never panic; a refused value is named by its key; a value it
//! accepts must give a design whose every derived quantity is finite. Then
//! the whole-document classes: duplicate keys, encodings, poles.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use hydroservo::control::ControlLaw;
use hydroservo_study::scenario::{self, InputError, Scenario, to_toml};

const PRESETS: [&str; 6] =
    ["fig7-aflsc-lab", "fig2-flpc-sim", "fig7-aflsc-lab-kalman", "single-rod-pid-step", "open-loop-sine", "linear-sim"];

/// Every numeric leaf of `t`, as a path of keys and array indices.
fn numeric_paths(t: &toml::Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match t {
        toml::Value::Table(t) => {
            for (k, v) in t {
                path.push(k.clone());
                numeric_paths(v, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                path.push(i.to_string());
                numeric_paths(v, path, out);
                path.pop();
            }
        }
        toml::Value::Float(_) | toml::Value::Integer(_) => out.push(path.clone()),
        _ => {}
    }
}

fn set(doc: &mut toml::Value, path: &[String], value: toml::Value) {
    let mut v = doc;
    for p in &path[..path.len() - 1] {
        v = match v {
            toml::Value::Table(t) => t.get_mut(p).unwrap(),
            toml::Value::Array(a) => &mut a[p.parse::<usize>().unwrap()],
            _ => unreachable!(),
        };
    }
    match v {
        toml::Value::Table(t) => {
            t.insert(path.last().unwrap().clone(), value);
        }
        toml::Value::Array(a) => a[path.last().unwrap().parse::<usize>().unwrap()] = value,
        _ => unreachable!(),
    }
}

fn load(text: &str) -> Result<Result<Scenario, InputError>, String> {
    catch_unwind(AssertUnwindSafe(|| scenario::from_text(text, "case", "case", Path::new("."))))
        .map_err(|p| p.downcast_ref::<String>().cloned().unwrap_or_else(|| format!("{:?}", p.downcast_ref::<&str>())))
}

/// The dotted key a user writes for `path` (array elements by their table's key).
fn dotted(path: &[String]) -> String {
    path.iter().filter(|p| p.parse::<usize>().is_err()).cloned().collect::<Vec<_>>().join(".")
}

#[test]
fn every_numeric_key_with_every_bad_value_is_named_or_designs_finitely() {
    let values: Vec<(&str, toml::Value)> = vec![
        ("nan", toml::Value::Float(f64::NAN)),
        ("inf", toml::Value::Float(f64::INFINITY)),
        ("-inf", toml::Value::Float(f64::NEG_INFINITY)),
        ("-1", toml::Value::Float(-1.0)),
        ("0", toml::Value::Float(0.0)),
        ("1e300", toml::Value::Float(1e300)),
        ("1e-300", toml::Value::Float(1e-300)),
        ("a string", toml::Value::String("12".into())),
        ("a table", toml::Value::Table(toml::Table::new())),
    ];
    let mut cases = 0;
    let mut failures = Vec::new();
    for preset in PRESETS {
        let base = scenario::load_preset(preset).unwrap();
        let doc: toml::Value = toml::from_str(&to_toml(&base.resolved)).unwrap();
        let mut paths = Vec::new();
        numeric_paths(&doc, &mut Vec::new(), &mut paths);
        for path in &paths {
            for (label, value) in &values {
                let mut d = doc.clone();
                set(&mut d, path, value.clone());
                let text = toml::to_string(&d).unwrap();
                cases += 1;
                let key = dotted(path);
                match load(&text) {
                    Err(panic) => failures.push(format!("{preset}: {key} = {label}: panicked: {panic}")),
                    Ok(Err(e)) => {
                        let msg = e.to_string();
                        // The key's last part, at least, is named (a cross-key
                        // rule names the pair; a wrong type the line).
                        let leaf = path.iter().rev().find(|p| p.parse::<usize>().is_err()).unwrap();
                        // The three forms of the piston areas are reported as the areas.
                        let named = msg.contains(leaf.as_str())
                            || (["piston_area", "bore_diameter", "rod_diameter"].contains(&leaf.as_str())
                                && msg.contains("area_a"));
                        if !named {
                            failures.push(format!("{preset}: {key} = {label}: message does not name {leaf}: {msg}"));
                        }
                        if msg.len() > 1200 || msg.contains("0000000000000000000") {
                            failures.push(format!("{preset}: {key} = {label}: message too long: {msg}"));
                        }
                    }
                    Ok(Ok(s)) => {
                        for a in &s.axes {
                            for p in a.axis.controller.parameters() {
                                if !p.value.is_finite() {
                                    failures.push(format!(
                                        "{preset}: {key} = {label}: accepted, but {} has {} = {}",
                                        a.name, p.name, p.value
                                    ));
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(cases > 2000, "{cases} cases");
    assert!(failures.is_empty(), "{} of {cases} cases failed:\n{}", failures.len(), failures.join("\n"));
}

/// Whole-document classes: each refused with its line or key, never a panic.
#[test]
fn document_classes_are_refused_with_line_or_key() {
    let dir = tempfile::tempdir().unwrap();
    let csv = |name: &str, body: &str| {
        std::fs::write(dir.path().join(name), body).unwrap();
        format!(
            "[plant]\nkind = \"actuator\"\n[hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\nsignal = \"csv\"\nfile = \"{name}\"\n"
        )
    };
    let flpc = |poles: &str| format!("[hss1.control]\nkind = \"flpc\"\npoles = {poles}\n");
    let cases: Vec<(String, &[&str])> = vec![
        ("duration = 1.0\nduration = 2.0\n".into(), &["line 2", "duplicate key"]),
        ("[hss1]\n[hss1]\n".into(), &["line 2"]),
        ("duration = \"12\"\n".into(), &["duration", "line 1"]),
        ("duration = [1.0]\n".into(), &["duration", "line 1"]),
        ("[hss1.control]\nkind = 3\n".into(), &["kind"]),
        ("\u{feff}duration = 1.0\nsample_rate = -5.0\n".into(), &["sample_rate = -5"]),
        ("duration = 1.0\r\nsample_rate = 0.0\r\n".into(), &["sample_rate = 0"]),
        ("[hss1.control]\nkind = \"flp\u{e7}\"\n".into(), &["hss1.control.kind", "one of"]),
        (flpc("[\"-150\", \"-100+40i\"]"), &["hss1.control.poles", "a list of 3 poles"]),
        (flpc("[\"150\", \"-100+40i\", \"-100-40i\"]"), &["hss1.control.poles", "negative real part (got 150)"]),
        (flpc("[\"-150\", \"-100+40i\", \"-100-30i\"]"), &["hss1.control.poles"]),
        (flpc("[\"abc\", \"-100+40i\", \"-100-40i\"]"), &["hss1.control.poles = \"abc\""]),
        (flpc("[\"-150\", \"-100\"]"), &["hss1.control.poles", "3"]),
        (flpc("[\"nan\", \"-100+40i\", \"-100-40i\"]"), &["hss1.control.poles = \"nan\""]),
        (csv("missing.csv", "").replace("missing.csv", "nowhere.csv"), &["nowhere.csv"]),
        (csv("empty.csv", ""), &["empty.csv"]),
        (csv("words.csv", "t,u\n0,a\n1,0.5\n"), &["words.csv, row 2", "two numbers"]),
        (csv("back.csv", "0,0\n2,0.5\n1,0.2\n"), &["back.csv, row 3", "strictly increasing"]),
        (csv("nan.csv", "0,0\n1,nan\n"), &["nan.csv, row 2", "u = NaN"]),
        (csv("big.csv", "0,0\n1,7\n"), &["big.csv, row 2", "u = 7: must be in [-1, 1]"]),
        (csv("short.csv", "0\n1,0.5\n"), &["short.csv, row 1", "two numbers"]),
    ];
    let mut failures = Vec::new();
    for (text, needles) in &cases {
        match load_in(text, dir.path()) {
            Err(panic) => failures.push(format!("{text:?}: panicked: {panic}")),
            Ok(Ok(_)) => failures.push(format!("{text:?}: accepted")),
            Ok(Err(e)) => {
                let msg = e.to_string();
                for n in *needles {
                    if !msg.contains(n) {
                        failures.push(format!("{text:?}: {n:?} not in: {msg}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn load_in(text: &str, dir: &Path) -> Result<Result<Scenario, InputError>, String> {
    catch_unwind(AssertUnwindSafe(|| scenario::from_text(text, "case", "case", dir))).map_err(|_| "panic".to_string())
}
