//! The keys a fit varies, and the model they set: the base scenario with
//! each fitted key's value written in and resolved again, so that every
//! range check and every derived quantity (the valve gain from the rated
//! flow, the chamber volumes) follows from the value as it does in a run.
//!
//! A key is fitted on a log scale, `p = p_0 e^theta` with `p_0` its value
//! in the base, so that it stays positive and every parameter's step is
//! relative. Bounds default to a factor of ten either side of `p_0`.

use std::path::{Path, PathBuf};

use crate::error::{InputError, Res};
use crate::scenario::{self, Scenario, lookup::declared_key};
use crate::sweep::draw::{get_key, set_key};

/// Default bounds: this factor below and above the base's value.
pub const DEFAULT_BOUND_FACTOR: f64 = 10.0;

/// One fitted key.
#[derive(Debug, Clone, PartialEq)]
pub struct FitKey {
    /// Dotted key, as in the scenario file: `hss1.cylinder.bulk_modulus`.
    pub key: String,
    /// Its unit in the file (`Pa`, `L/min`; empty for none).
    pub unit: String,
    /// Its value in the base scenario: the initial guess, in the file's unit.
    pub initial: f64,
    /// Lower bound, in the file's unit, > 0.
    pub low: f64,
    /// Upper bound, in the file's unit.
    pub high: f64,
}

impl FitKey {
    /// The value at log-scale coordinate `theta`.
    pub fn value(&self, theta: f64) -> f64 {
        self.initial * theta.exp()
    }

    /// The log-scale bounds `(ln(low / p_0), ln(high / p_0))`.
    pub fn theta_bounds(&self) -> (f64, f64) {
        ((self.low / self.initial).ln(), (self.high / self.initial).ln())
    }
}

fn bad(msg: String) -> InputError {
    InputError::Message(format!("--fit {msg}"))
}

/// Parses `--fit` items, `KEY` or `KEY=LOW..HIGH` (in the key's unit),
/// against the resolved base scenario.
pub fn parse_fit(items: &[String], base: &Scenario) -> Res<Vec<FitKey>> {
    let mut keys: Vec<FitKey> = Vec::new();
    for item in items.iter().flat_map(|s| s.split(',')).map(str::trim).filter(|s| !s.is_empty()) {
        let (key, bounds) = match item.split_once('=') {
            Some((k, b)) => (k.trim(), Some(b.trim())),
            None => (item, None),
        };
        if keys.iter().any(|k| k.key == key) {
            return Err(bad(format!("{key}: given twice")));
        }
        let declared = declared_key(&base.resolved, key).ok_or_else(|| {
            bad(format!("{key}: no such key in this scenario (the keys are those of docs/scenario-reference.md, e.g. hss1.cylinder.bulk_modulus)"))
        })?;
        let initial = match get_key(&base.resolved, key) {
            Some(toml::Value::Float(x)) => *x,
            Some(toml::Value::Integer(_)) => {
                return Err(bad(format!("{key}: a whole number; only keys of continuous value can be fitted")));
            }
            Some(other) => return Err(bad(format!("{key}: holds {}, not a number", other.type_str()))),
            None => return Err(bad(format!("{key}: absent from the resolved scenario (an optional key left out)"))),
        };
        if !(initial > 0.0 && initial.is_finite()) {
            return Err(bad(format!(
                "{key} = {initial}: a fit works on a log scale and needs a positive initial value; set one in the base scenario"
            )));
        }
        let (low, high) = match bounds {
            None => (initial / DEFAULT_BOUND_FACTOR, initial * DEFAULT_BOUND_FACTOR),
            Some(b) => parse_bounds(key, b, initial)?,
        };
        keys.push(FitKey { key: key.to_string(), unit: declared.unit.0.to_string(), initial, low, high });
    }
    if keys.is_empty() {
        return Err(bad("names no key: give KEY[,KEY...]".into()));
    }
    Ok(keys)
}

fn parse_bounds(key: &str, text: &str, initial: f64) -> Res<(f64, f64)> {
    let form = || {
        bad(format!(
            "{key}={text}: bounds are LOW..HIGH, two numbers with 0 < LOW < {initial} (the base's value) < HIGH"
        ))
    };
    let (a, b) = text.split_once("..").ok_or_else(form)?;
    let low: f64 = a.trim().parse().map_err(|_| form())?;
    let high: f64 = b.trim().parse().map_err(|_| form())?;
    if !(low > 0.0 && low < initial && initial < high && high.is_finite()) {
        return Err(form());
    }
    Ok((low, high))
}

/// The base scenario as a table, with what resolving it needs.
#[derive(Debug, Clone)]
pub struct Model {
    /// The base scenario's text as a table (the file as written, for `fitted.toml`).
    pub file: toml::Table,
    /// The base resolved: every default written out; each evaluation edits a copy.
    pub resolved: toml::Table,
    /// The base scenario's name.
    pub name: String,
    /// Where its relative paths start.
    pub dir: PathBuf,
}

impl Model {
    /// The model of `base`, read from `file_text`.
    pub fn new(file_text: &str, origin: &str, base: &Scenario, dir: &Path) -> Res<Model> {
        let file = toml::from_str(file_text).map_err(|e| crate::error::toml_syntax(origin, file_text, &e))?;
        Ok(Model { file, resolved: base.resolved.clone(), name: base.name.clone(), dir: dir.to_path_buf() })
    }

    /// The scenario with `keys` at `values` (file units): set in the
    /// resolved base and resolved again, every range checked.
    pub fn scenario(&self, keys: &[FitKey], values: &[f64]) -> Res<Scenario> {
        let mut table = self.resolved.clone();
        set_values(&mut table, keys, values)?;
        let text = toml::to_string(&table).map_err(|e| InputError::Message(e.to_string()))?;
        scenario::from_text(&text, "the fitted model", &self.name, &self.dir)
    }

    /// The base file with `keys` at `values`: `fitted.toml`.
    pub fn fitted_text(&self, keys: &[FitKey], values: &[f64]) -> Res<String> {
        let mut table = self.file.clone();
        set_values(&mut table, keys, values)?;
        toml::to_string(&table).map_err(|e| InputError::Message(e.to_string()))
    }
}

fn set_values(table: &mut toml::Table, keys: &[FitKey], values: &[f64]) -> Res<()> {
    for (k, v) in keys.iter().zip(values) {
        set_key(table, &k.key, toml::Value::Float(*v)).map_err(InputError::Message)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(items: &str) -> Result<Vec<FitKey>, String> {
        let s = crate::scenario::load_preset("open-loop-sine").unwrap();
        parse_fit(&[items.to_string()], &s).map_err(|e| e.to_string())
    }

    #[test]
    fn keys_are_read_with_their_values_units_and_bounds() {
        let k = fit("hss1.cylinder.bulk_modulus, hss2.valve.rated_flow_lpm=5..20").unwrap();
        assert_eq!((k[0].initial, k[0].low, k[0].high, k[0].unit.as_str()), (1e9, 1e8, 1e10, "Pa"));
        assert_eq!((k[1].initial, k[1].low, k[1].high, k[1].unit.as_str()), (10.0, 5.0, 20.0, "L/min"));
        let (lo, hi) = k[1].theta_bounds();
        assert!((k[1].value(lo) - 5.0).abs() < 1e-12 && (k[1].value(hi) - 20.0).abs() < 1e-12);
    }

    #[test]
    fn bad_keys_and_bounds_are_refused_with_the_reason() {
        assert!(fit("hss1.cylinder.nope").unwrap_err().contains("no such key"));
        assert!(fit("hss1.cylinder.cavitation").unwrap_err().contains("holds string, not a number"));
        assert!(fit("integrator.substeps").unwrap_err().contains("a whole number"));
        assert!(fit("hss1.cylinder.coulomb_friction").unwrap_err().contains("needs a positive initial value"));
        let e = fit("hss1.cylinder.bulk_modulus=2e9..3e9").unwrap_err();
        assert!(e.contains("0 < LOW < 1000000000 (the base's value) < HIGH"), "{e}");
        assert!(fit("hss1.cylinder.bulk_modulus=a..b").unwrap_err().contains("bounds are LOW..HIGH"));
        assert!(fit("hss1.cylinder.bulk_modulus,hss1.cylinder.bulk_modulus").unwrap_err().contains("given twice"));
    }

    #[test]
    fn a_model_sets_its_keys_in_the_resolved_scenario() {
        let s = crate::scenario::load_preset("open-loop-sine").unwrap();
        let text = crate::presets::get("open-loop-sine").unwrap();
        let m = Model::new(text, "preset", &s, Path::new(".")).unwrap();
        let keys = fit("hss1.cylinder.viscous_friction").unwrap();
        let fitted = m.scenario(&keys, &[1234.0]).unwrap();
        assert_eq!(fitted.plant.actuator(0).friction.viscous, 1234.0);
        let e = m.scenario(&keys, &[-1.0]).unwrap_err().to_string();
        assert!(e.contains("viscous_friction"), "{e}");
        assert!(m.fitted_text(&keys, &[1234.0]).unwrap().contains("viscous_friction = 1234.0"));
    }
}
