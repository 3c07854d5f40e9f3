//! The declaration of a dotted key of a resolved scenario
//! (`hss1.cylinder.bulk_modulus`, `plant.arm.payload`): the walk from the
//! top level through tables, kinds (the kind the resolved scenario names
//! there, and its second kind) and named tables, as the parsing walks them.
//! A sweep reads a varied key's unit from it.

use super::keys::{Key, Registry, TableSpec, Type};
use super::resolve::SCENARIO;

/// The keys of the table a `kind` registry chooses at `table` (the kind,
/// its second kind if it has one, and their keys).
fn kind_keys(registry: &'static dyn Registry, table: &toml::Table) -> Vec<&'static Key> {
    let mut keys = vec![registry.choose()];
    let chosen = table.get(registry.choose().name).and_then(toml::Value::as_str);
    let Some((spec, sub)) = chosen.and_then(|name| registry.kind(name)) else { return keys };
    keys.extend(spec.keys());
    if let Some(sub) = sub {
        keys.push(sub.choose());
        let chosen = table.get(sub.choose().name).and_then(toml::Value::as_str);
        if let Some((spec, _)) = chosen.and_then(|name| sub.kind(name)) {
            keys.extend(spec.keys());
        }
    }
    keys
}

fn spec_keys(spec: &'static TableSpec) -> Vec<&'static Key> {
    spec.keys().collect()
}

/// The declaration of dotted key `path` in the resolved scenario
/// `resolved`; `None` for a key the scenario does not declare there.
pub fn declared_key(resolved: &toml::Table, path: &str) -> Option<&'static Key> {
    let parts: Vec<&str> = path.split('.').collect();
    let mut keys = spec_keys(&SCENARIO);
    let mut table = resolved;
    let mut k = 0;
    while k < parts.len() {
        let key = *keys.iter().find(|key| key.name == parts[k])?;
        if k + 1 == parts.len() {
            return Some(key);
        }
        let inner = table.get(parts[k])?.as_table()?;
        match key.kind {
            Type::Table(spec) => {
                keys = spec_keys(spec);
                table = inner;
            }
            Type::Kind(registry) => {
                keys = kind_keys(registry, inner);
                table = inner;
            }
            Type::Named(spec) => {
                k += 1;
                table = inner.get(*parts.get(k)?)?.as_table()?;
                if k + 1 == parts.len() {
                    return None;
                }
                keys = spec_keys(spec);
            }
            _ => return None,
        }
        k += 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Keys of plain tables, of kinds and of named axes, with the units
    /// the scenario file writes them in.
    #[test]
    fn keys_are_found_with_their_units() {
        let s = crate::scenario::load_preset("fig7-aflsc-lab").unwrap();
        let unit = |path: &str| declared_key(&s.resolved, path).map(|k| k.unit.0);
        assert_eq!(unit("hss1.cylinder.bulk_modulus"), Some("Pa"));
        assert_eq!(unit("hss2.cylinder.coulomb_friction"), Some("N"));
        assert_eq!(unit("plant.arm.payload"), Some("kg"));
        assert_eq!(unit("duration"), Some("s"));
        assert_eq!(unit("hss1.cylinder.nope"), None);
        assert_eq!(unit("nope"), None);
        let named = crate::scenario::load_preset("three-link-flsc-sim").unwrap();
        let (name, _) = named.resolved["axis"].as_table().unwrap().iter().next().unwrap();
        let found = declared_key(&named.resolved, &format!("axis.{name}.cylinder.bulk_modulus"));
        assert_eq!(found.map(|k| k.unit.0), Some("Pa"));
        assert_eq!(declared_key(&named.resolved, &format!("axis.{name}")).map(|k| k.name), None);
    }
}
