//! The scenario's keys as FMU parameters: every number, whole number and
//! flag of the resolved scenario (`scenario.toml`, every default written
//! out) outside arrays, by its dotted path (`hss1.cylinder.bulk_modulus`,
//! `integrator.substeps`), in the file's unit. An importer that changes
//! one gets the scenario resolved again with the new value, so that every
//! check and message of the scenario file applies.

use std::path::Path;

use super::part::{Causality, VarType, Variable};
use crate::scenario::keys::Type;
use crate::scenario::lookup::declared_key;
use crate::scenario::{Scenario, from_text, to_toml};

/// One scenario key as a parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Its dotted path in the resolved scenario.
    pub path: String,
    /// Real, Integer or Boolean.
    pub kind: VarType,
}

/// The parameters of `s`, in the order of the resolved scenario, each with
/// its variable (unit and line of its declaration).
pub fn parameters(s: &Scenario) -> Vec<(Parameter, Variable)> {
    let mut out = Vec::new();
    walk(&s.resolved, &s.resolved, "", &mut out);
    out
}

fn walk(root: &toml::Table, table: &toml::Table, prefix: &str, out: &mut Vec<(Parameter, Variable)>) {
    for (name, value) in table {
        let path = if prefix.is_empty() { name.clone() } else { format!("{prefix}.{name}") };
        let (kind, start) = match value {
            toml::Value::Table(inner) => {
                walk(root, inner, &path, out);
                continue;
            }
            toml::Value::Float(v) => (VarType::Real, *v),
            // FMI's Integer is 32 bits: a larger whole number (a seed) stays
            // in the scenario only.
            toml::Value::Integer(v) if i32::try_from(*v).is_ok() => (VarType::Integer, *v as f64),
            toml::Value::Boolean(v) => (VarType::Boolean, f64::from(u8::from(*v))),
            _ => continue,
        };
        let Some(key) = declared_key(root, &path) else { continue };
        let kind = match (key.kind, kind) {
            // A number written as a whole number is still a number.
            (Type::Number, VarType::Integer) => VarType::Real,
            (Type::Number, k) | (Type::Integer, k @ VarType::Integer) | (Type::Bool, k @ VarType::Boolean) => k,
            _ => continue,
        };
        let variable = Variable {
            name: path.clone(),
            kind,
            causality: Causality::Parameter,
            unit: key.unit.0.to_string(),
            description: key.doc.to_string(),
            start,
        };
        out.push((Parameter { path, kind }, variable));
    }
}

/// `base` with each `(parameter, value)` written into its resolved table
/// and resolved again; the error is the scenario file's, naming the key,
/// the value and the allowed range. `base_dir` anchors relative paths.
pub fn with_values(base: &Scenario, values: &[(&Parameter, f64)], base_dir: &Path) -> Result<Scenario, String> {
    let mut table = base.resolved.clone();
    for (p, v) in values {
        let value = match p.kind {
            VarType::Real => toml::Value::Float(*v),
            VarType::Integer => toml::Value::Integer(*v as i64),
            VarType::Boolean => toml::Value::Boolean(*v != 0.0),
        };
        let mut parts = p.path.split('.').peekable();
        let mut t = &mut table;
        while let Some(part) = parts.next() {
            if parts.peek().is_none() {
                t.insert(part.to_string(), value.clone());
                break;
            }
            t = t
                .get_mut(part)
                .and_then(toml::Value::as_table_mut)
                .ok_or_else(|| format!("parameter {} is not in the scenario", p.path))?;
        }
    }
    let origin = "the FMU's parameters";
    from_text(&to_toml(&table), origin, &base.name, base_dir).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The keys of fig3 with their file units, and a changed key taking
    /// effect (and a value out of range refused by name).
    #[test]
    fn scenario_keys_become_parameters_and_back() {
        let s = crate::scenario::load_preset("fig3-flsc-sim").unwrap();
        let params = parameters(&s);
        let find = |n: &str| params.iter().find(|(p, _)| p.path == n).map(|(_, v)| v.clone());
        let substeps = find("integrator.substeps").unwrap();
        assert_eq!((substeps.kind, substeps.start), (VarType::Integer, 1.0));
        assert_eq!(find("sample_rate").unwrap().start, 5000.0);
        assert!(params.iter().any(|(_, v)| v.unit == "bar"), "supply pressure in bar");
        let p = params.iter().find(|(p, _)| p.path == "sample_rate").unwrap();
        let changed = with_values(&s, &[(&p.0, 2000.0)], Path::new(".")).unwrap();
        assert_eq!(changed.config.sample_rate, 2000.0);
        let e = with_values(&s, &[(&p.0, -1.0)], Path::new(".")).unwrap_err();
        assert!(e.contains("sample_rate"), "{e}");
    }
}
