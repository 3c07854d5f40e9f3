//! `docs/scenario-reference.md`: every key of the scenario file, written
//! from the declarations ([`super::keys`]) alone, so that the page cannot
//! disagree with what the parser accepts. A default that the plant or other
//! keys decide is shown with the values it takes in a small scenario that
//! selects the table's kind (the reference robot, both axes).

use std::fmt::Write;
use std::path::Path;

use super::keys::{DefaultValue, Key, Range, Registry, TableSpec, Type, in_unit};
use super::load::from_text;
use super::resolve::SCENARIO;

/// Headings deeper than this are written as bold lines.
const DEEPEST_HEADING: usize = 4;

/// The page.
pub fn markdown() -> String {
    let mut page = String::from(
        "# Scenario reference\n\n\
         Every key of a scenario file, its unit, the values it allows, its default and what it is. \
         This page is generated from the declarations in `crates/hydroservo-study/src/scenario/` \
         (`hydroservo scenario-reference` prints it; a test fails when this file differs).\n\n\
         - Units are SI unless the key's name says otherwise (`_bar`, `_lpm` for L/min, `_deg`, `_um`, `_hz`).\n\
         - Every key is optional unless its default says *required*. Unknown keys, and keys that do not \
           belong to the table's kind, are refused with their line and column.\n\
         - A table with a `kind` (or `method`, `signal`, `estimator`) has the keys of the kind it names.\n\
         - `axis.NAME` stands for each axis, named as the file likes (`[axis.boom]`, `[axis.arm]`), in the \
           plant's order: joint 1 first. The robot and actuator plants also take the earlier form, `[hss1]` and \
           `[hss2]`, with the same keys (the paper's presets use it); a file uses one form or the other.\n\
         - `hydroservo show NAME` prints a built-in scenario; `scenario.toml` beside each run's outputs \
           is the scenario with every default written out.\n",
    );
    table(&mut page, &SCENARIO, "", 2, None);
    page
}

fn heading(page: &mut String, depth: usize, text: &str) {
    if depth <= DEEPEST_HEADING {
        let _ = write!(page, "\n{} {text}\n\n", "#".repeat(depth));
    } else {
        let _ = write!(page, "\n**{text}**\n\n");
    }
}

/// A table's keys, then its sub-tables and kinds, each under its heading;
/// `example` is the scenario of the kind the table belongs to, for the
/// values of its computed defaults (without one, the default scenario's).
fn table(page: &mut String, spec: &'static TableSpec, path: &str, depth: usize, example: Option<&Example>) {
    let title = if path.is_empty() { "Top level".to_string() } else { format!("`[{path}]`") };
    heading(page, depth, &title);
    let _ = writeln!(page, "{}.", capitalised(spec.doc));
    let default;
    let example = match example {
        Some(e) => e,
        None => {
            default = Example::for_path(path, None, None);
            &default
        }
    };
    keys(page, spec, path, example);
    for key in spec.keys() {
        let sub = if path.is_empty() { key.name.to_string() } else { format!("{path}.{}", key.name) };
        match key.kind {
            // The axes share one table, `[axis.NAME]`; its earlier form,
            // `[hss1]` and `[hss2]`, is the same table.
            Type::Named(s) => table(page, s, s.path, depth + 1, None),
            Type::Table(s) if s.path == "axis.NAME" => {}
            Type::Table(s) => table(page, s, &sub, depth + 1, Some(example)),
            Type::Tables(s) => table(page, s, &format!("[{sub}]"), depth + 1, Some(example)),
            Type::Kind(r) => kinds(page, r, &sub, depth + 1),
            _ => {}
        }
    }
}

/// A table with a kind: the key that chooses, then each kind's keys.
fn kinds(page: &mut String, r: &'static dyn Registry, path: &str, depth: usize) {
    heading(page, depth, &format!("`[{path}]`"));
    let choose = r.choose();
    let _ = writeln!(
        page,
        "{}. `{}` chooses one of {} (default: {}).",
        capitalised(choose.doc),
        choose.name,
        r.quoted(),
        default_words(choose.default)
    );
    for name in r.names() {
        let Some((spec, sub)) = r.kind(name) else { continue };
        heading(page, depth + 1, &format!("`{} = \"{name}\"`", choose.name));
        let _ = writeln!(page, "{}.", capitalised(spec.doc));
        if spec.keys().next().is_some() {
            keys(page, spec, path, &Example::for_path(path, Some((choose.name, name)), None));
        }
        if let Some(sub) = sub {
            let sub_key = sub.choose();
            let _ = writeln!(
                page,
                "\n{}: `{}` chooses one of {} (default: {}), each with its own keys.",
                capitalised(sub_key.doc),
                sub_key.name,
                sub.quoted(),
                default_words(sub_key.default)
            );
            for s in sub.names() {
                let Some((sub_spec, _)) = sub.kind(s) else { continue };
                heading(page, depth + 2, &format!("`{} = \"{name}\"`, `{} = \"{s}\"`", choose.name, sub_key.name));
                let _ = writeln!(page, "{}.", capitalised(sub_spec.doc));
                let example = Example::for_path(path, Some((choose.name, name)), Some((sub_key.name, s)));
                if sub_spec.keys().next().is_some() {
                    keys(page, sub_spec, path, &example);
                }
            }
        }
    }
    // Tables that several kinds share (the controller's model), once.
    let mut shown: Vec<&TableSpec> = Vec::new();
    for name in r.names() {
        let Some((spec, _)) = r.kind(name) else { continue };
        for key in spec.keys() {
            if let Type::Table(s) = key.kind
                && !shown.iter().any(|t| std::ptr::eq(*t, s))
            {
                shown.push(s);
                let example = Example::for_path(path, Some((choose.name, name)), None);
                table(page, s, &format!("{path}.{}", key.name), depth + 1, Some(&example));
            }
        }
    }
}

fn keys(page: &mut String, spec: &'static TableSpec, path: &str, example: &Example) {
    let rows: Vec<&Key> = spec.keys().filter(|k| !k.is_table()).collect();
    if rows.is_empty() {
        return;
    }
    page.push_str("\n| key | unit | allowed | default | what it is |\n|---|---|---|---|---|\n");
    for k in rows {
        let unit = if k.unit.0.is_empty() || !matches!(k.kind, Type::Number | Type::Numbers) {
            "".to_string()
        } else {
            k.unit.0.to_string()
        };
        let mut default = match (spec.defaults, k.default) {
            (Some(words), DefaultValue::Si(_) | DefaultValue::Computed(_)) => words.to_string(),
            (None, DefaultValue::Si(v)) => rounded(in_unit(v, k.unit)),
            (_, other) => default_words(other),
        };
        if ((spec.defaults.is_some() && matches!(k.default, DefaultValue::Si(_)))
            || matches!(k.default, DefaultValue::Computed(_)))
            && let Some(values) = example.values(path, k.name)
        {
            default = format!("{default}: {values}");
        }
        let _ = writeln!(
            page,
            "| `{}` | {} | {} | {} | {} |",
            k.name,
            cell(&unit),
            cell(&allowed(k)),
            cell(&default),
            cell(k.doc)
        );
    }
}

fn cell(s: &str) -> String {
    if s.is_empty() { "".into() } else { s.replace('|', "\\|") }
}

/// `s` with a capital, unless it opens with a symbol (`x_d = ...`, `u = value`).
fn capitalised(s: &str) -> String {
    let mut words = s.split(' ');
    let first = words.next().unwrap_or("");
    if first.contains('_') || words.next() == Some("=") {
        return s.to_string();
    }
    let mut c = s.chars();
    c.next().map_or_else(String::new, |f| f.to_uppercase().collect::<String>() + c.as_str())
}

/// A number in short form: `1e-13`, `0.7`, `120`.
fn number(v: f64) -> String {
    hydroservo::error::short(v)
}

/// A computed value to six significant digits: `679.127`, `0.45`.
fn rounded(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return number(v);
    }
    if !(1e-3..1e6).contains(&v.abs()) {
        let r: f64 = format!("{v:.5e}").parse().unwrap_or(v);
        return format!("{r:e}");
    }
    let digits = (5 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    match s.parse::<f64>() {
        Ok(x) if (x - v).abs() <= 1e-5 * v.abs() && s.len() <= 12 => s,
        _ => number(v),
    }
}

fn allowed(k: &Key) -> String {
    let what = match k.kind {
        Type::Bool => return "`true` or `false`".into(),
        Type::Text => return "a string".into(),
        Type::Texts => return "a list of strings".into(),
        Type::Numbers => "a list of numbers",
        Type::Integer => "an integer",
        _ => "",
    };
    let range = match k.range {
        Range::Any => String::new(),
        Range::Finite => "finite".into(),
        Range::Positive => "> 0".into(),
        Range::NonNegative => ">= 0".into(),
        Range::Closed(lo, hi) => format!("in [{}, {}]", number(lo), number(hi)),
        Range::Above(lo, hi) => format!("in ({}, {}]", number(lo), number(hi)),
        Range::Integers(lo, hi) => format!("in [{lo}, {hi}]"),
        Range::Depends(words) => words.to_string(),
    };
    match (what.is_empty(), range.is_empty()) {
        (true, _) => range,
        (false, true) => what.to_string(),
        (false, false) => format!("{what}, {range}"),
    }
}

fn default_words(d: DefaultValue) -> String {
    match d {
        DefaultValue::Si(_) => String::new(),
        DefaultValue::Flag(b) => format!("`{b}`"),
        DefaultValue::Text(t) if t.starts_with('[') => format!("`{t}`"),
        DefaultValue::Text(t) => format!("`\"{t}\"`"),
        DefaultValue::Computed(words) => words.to_string(),
        DefaultValue::Required => "*required*".into(),
        DefaultValue::Absent("") => "absent".into(),
        DefaultValue::Absent(words) => format!("absent: {words}"),
    }
}

/// The resolved values of a small scenario that selects a table's kind: the
/// values a computed default takes there.
struct Example {
    resolved: Option<toml::Table>,
}

impl Example {
    /// The scenario with the table at `path` of kind `kind` (and second
    /// kind `sub`), everything else default.
    fn for_path(path: &str, kind: Option<(&str, &str)>, sub: Option<(&str, &str)>) -> Example {
        let mut text = String::new();
        let table = path.replace("axis.NAME", "hss1");
        if let Some((key, name)) = kind {
            if table.starts_with("plant") && name != "robot" {
                let _ = writeln!(text, "[plant]\nkind = \"{name}\"");
                text.push_str(match name {
                    "three-link" => "[axis.shoulder]\n[axis.elbow]\n[axis.wrist]\n",
                    "masses" => "[axis.hss1]\n",
                    _ => "",
                });
            } else if table == "supply" {
                let _ = writeln!(text, "[supply]\nkind = \"{name}\"");
                if name == "pump" {
                    text.push_str("flow_lpm = 20.0\n");
                }
            } else if table == "hss1.control" {
                if name == "open-loop" {
                    text.push_str("[hss1.reference]\nkind = \"none\"\n");
                }
                let _ = writeln!(text, "[{table}]\n{key} = \"{name}\"");
                if name == "pid" {
                    text.push_str("k_p = 4.0\n");
                }
            } else if !table.starts_with("plant") {
                let _ = writeln!(text, "[{table}]\n{key} = \"{name}\"");
            }
            if let Some((sub_key, s)) = sub {
                let _ = writeln!(text, "{sub_key} = \"{s}\"");
            }
        }
        let resolved = from_text(&text, "example", "example", Path::new(".")).ok().map(|s| s.resolved);
        Example { resolved }
    }

    /// The values of key `name` of the table at `path` (each axis's, for an
    /// `axis.NAME` table), as the resolved scenario writes them.
    fn values(&self, path: &str, name: &str) -> Option<String> {
        let resolved = self.resolved.as_ref()?;
        let get = |p: &str| -> Option<String> {
            let mut v: &toml::Value = resolved.get(p.split('.').next()?)?;
            for part in p.split('.').skip(1) {
                v = v.as_table()?.get(part)?;
            }
            let v = v.as_table()?.get(name)?;
            Some(match v {
                toml::Value::Float(x) => rounded(*x),
                other => other.to_string(),
            })
        };
        if path.contains("axis.NAME") {
            let per: Vec<(String, String)> = ["hss1", "hss2"]
                .iter()
                .filter_map(|a| get(&path.replace("axis.NAME", a)).map(|v| (a.to_string(), v)))
                .collect();
            match per.as_slice() {
                [] => None,
                [(_, v)] => Some(v.clone()),
                [(_, a), (_, b)] if a == b => Some(a.clone()),
                _ => Some(per.iter().map(|(a, v)| format!("{v} ({a})")).collect::<Vec<_>>().join(", ")),
            }
        } else {
            get(path)
        }
    }
}
