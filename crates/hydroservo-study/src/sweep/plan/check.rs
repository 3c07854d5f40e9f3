//! A varied key checked against the base scenario before any sample runs:
//! the scenario is built with the key set to each value that bounds the
//! distribution (a uniform's ends, every listed value, the centre of a
//! normal or log-normal), so that a range reaching outside the key's own
//! allowed range is refused up front rather than found sample by sample.
//!
//! The same builds tell whether the key matters: when the scenario built
//! at two different values is the same (the plant, the axes with their
//! controllers and references, the sensors, the numerics, the windows),
//! the key has no effect on it (a spool frequency without spool dynamics)
//! and the sweep warns, for its samples would differ in their noise only.

use std::path::Path;

use super::super::draw::{get_key, set_key, toml_value};
use super::super::spec::Vary;
use crate::error::InputError;
use crate::scenario::{self, Scenario};

/// The base scenario that each check edits.
pub struct Base<'a> {
    /// Its text as a table.
    pub table: &'a toml::Table,
    /// Its resolved table (every default written out).
    pub resolved: &'a toml::Table,
    /// Its name.
    pub name: &'a str,
    /// Where its relative paths start.
    pub dir: &'a Path,
}

impl Base<'_> {
    /// The base with `key` set to `x`, built.
    fn with(&self, key: &str, x: f64, integer: bool) -> Result<Result<Scenario, InputError>, String> {
        let mut table = self.table.clone();
        set_key(&mut table, key, toml_value(x, integer))?;
        let text = toml::to_string(&table).map_err(|e| e.to_string())?;
        Ok(scenario::from_text(&text, &format!("the base with {key} = {x}"), self.name, self.dir))
    }
}

/// Everything a scenario builds into, as text: two builds that agree here
/// run the same, whatever their resolved texts say.
fn built_parts(s: &Scenario) -> String {
    format!("{:?}", (&s.plant, &s.axes, &s.sensors, &s.config, s.record_every, &s.windows))
}

/// `what = x` as a message names a value, with the rounding of an integer key.
fn named(what: &str, written: f64, x: f64) -> String {
    if written == x { format!("{what} = {x}") } else { format!("{what} = {written} (rounded to {x})") }
}

/// Checks varied key `v` against `base`: `Err` with the reason when the
/// sweep is refused, else the warnings for the sweep's start.
pub fn vary_key(v: &Vary, base: &Base) -> Result<Vec<String>, String> {
    let key = v.key.as_str();
    let round = |x: f64| if v.integer { x.round() } else { x };
    let mut warnings = Vec::new();
    let mut built: Vec<(f64, Scenario)> = Vec::new();
    for (what, written) in v.distribution.bounds() {
        let x = round(written);
        match base.with(key, x, v.integer)? {
            Ok(s) => built.push((x, s)),
            Err(e @ InputError::Syntax(_)) => return Err(format!("not accepted by the base scenario: {e}")),
            Err(e) => match e.parameter() {
                // The key's own range: every draw near this end is refused.
                Some((k, value, allowed)) if k == key => {
                    let reach = if v.distribution.tails().is_empty() { "reaches" } else { "is centred" };
                    return Err(format!(
                        "the distribution {reach} outside the key's range: {} gives {k} = {value}, \
                         which must be {allowed}",
                        named(&what, written, x)
                    ));
                }
                // Another key's range that depends on this one: samples
                // there are invalid, those elsewhere may run.
                _ => warnings.push(format!(
                    "sweep.vary key {key}: at {} the scenario is refused, so samples near it will be invalid: {e}",
                    named(&what, written, x)
                )),
            },
        }
    }
    for (what, written) in v.distribution.tails() {
        let x = round(written);
        match base.with(key, x, v.integer)? {
            Ok(s) => built.push((x, s)),
            Err(e) => {
                if let Some((k, value, allowed)) = e.parameter().filter(|(k, ..)| *k == key) {
                    warnings.push(format!(
                        "sweep.vary key {key}: 1 % of the draws or more fall outside the key's range \
                         and will be invalid samples: {what} = {x:.4} gives {k} = {value}, which must be {allowed}"
                    ));
                }
            }
        }
    }
    // A key that resolves to no number (a kind, a flag) is not one to vary.
    let resolved = built.first().map_or(base.resolved, |(_, s)| &s.resolved);
    match get_key(resolved, key) {
        Some(toml::Value::Float(_) | toml::Value::Integer(_)) => {}
        Some(other) => return Err(format!("not numeric (the scenario holds {} there)", other.type_str())),
        None => return Err("not a numeric key of the resolved scenario".into()),
    }
    let distinct: Vec<f64> = built.iter().map(|(x, _)| *x).fold(Vec::new(), |mut seen, x| {
        if !seen.contains(&x) {
            seen.push(x);
        }
        seen
    });
    if distinct.len() >= 2 {
        let first = built_parts(&built[0].1);
        if built[1..].iter().all(|(_, s)| built_parts(s) == first) {
            warnings.push(format!(
                "{key} has no effect on this scenario: it builds the same plant, controllers, sensors and \
                 numerics at {key} = {} and at {}, so the samples differ in their noise only \
                 (does the key need another one switched on?)",
                distinct[0], distinct[1]
            ));
        }
    }
    Ok(warnings)
}
