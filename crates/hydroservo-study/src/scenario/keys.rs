//! The scenario file's keys, declared once each: name, unit at the edge,
//! allowed range, default and a one-line description. From these
//! declarations come the parsing (unknown keys and wrong types with their
//! line and column), the range checks and their messages, the resolved
//! `scenario.toml`, the report's parameter tables and
//! `docs/scenario-reference.md`.
//!
//! A table with a `kind` (the plant, the sensors, the integrator, each
//! axis's reference and control) is a [`Kinds`] registry: each kind has
//! its own keys, and a kind may choose a second kind of its own (an
//! open-loop `signal`, a laboratory `estimator`). Every dispatch on a
//! `kind` string goes through a registry; an unknown kind is refused with
//! the list of known ones, never mapped to a default.

use hydroservo::error::SimError;
use hydroservo::math::{BAR, LITRE_PER_MINUTE, UM};

/// A unit at the edge of the scenario file: its name and its size in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit(pub &'static str, pub f64);

/// An SI unit, by name (`""` for none).
pub const fn si(name: &'static str) -> Unit {
    Unit(name, 1.0)
}

/// Pressure in bar.
pub const IN_BAR: Unit = Unit("bar", BAR);
/// Flow in L/min.
pub const IN_LPM: Unit = Unit("L/min", LITRE_PER_MINUTE);
/// Length in micrometres.
pub const IN_UM: Unit = Unit("um", UM);
/// Frequency in hertz, for a value used in rad/s.
pub const IN_HZ_AS_RAD: Unit = Unit("Hz", std::f64::consts::TAU);

/// `si` \[SI\] in `unit`, as the shortest decimal that converts back to `si`
/// exactly: the resolved scenario reads `position_noise_um = 5.0`, not
/// `5.000000000000001`, and a rerun gets the same SI value bit for bit.
pub fn in_unit(si: f64, unit: Unit) -> f64 {
    let plain = si / unit.1;
    if unit.1 == 1.0 || !plain.is_finite() {
        return plain;
    }
    (1..=17)
        .filter_map(|digits| format!("{plain:.*e}", digits - 1).parse::<f64>().ok())
        .find(|&x| x * unit.1 == si)
        .unwrap_or(plain)
}

/// The largest mass a key accepts \[kg\]: ten thousand tonnes, beyond any
/// load one servo cylinder moves (the heaviest hydraulic lifts share such
/// loads among many cylinders). A larger value is a typo or a unit slip,
/// and it makes the plant's dynamics stiff enough to stall the integrator.
pub const MAX_MASS_KG: f64 = 1e7;

/// A mass: above 0, at most [`MAX_MASS_KG`].
pub const MASS: Range = Range::Above(0.0, MAX_MASS_KG);
/// A payload: none, or at most [`MAX_MASS_KG`].
pub const PAYLOAD: Range = Range::Closed(0.0, MAX_MASS_KG);

/// What a key holds.
#[derive(Debug, Clone, Copy)]
pub enum Type {
    /// A number (an integer is read as one).
    Number,
    /// A whole number.
    Integer,
    /// `true` or `false`.
    Bool,
    /// A string.
    Text,
    /// A list of strings (poles).
    Texts,
    /// A list of numbers.
    Numbers,
    /// A table of its own keys.
    Table(&'static TableSpec),
    /// A table whose keys depend on its `kind`.
    Kind(&'static dyn Registry),
    /// An array of tables (`[[plant.payload_steps]]`), each with these keys.
    Tables(&'static TableSpec),
    /// A table of tables named by the user (`[axis.NAME]`), each with these keys.
    Named(&'static TableSpec),
}

/// What TOML calls the type of `v`, for messages.
pub fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// Whether `v` is of type `t`, or what was expected.
pub fn expected(t: Type, v: &toml::Value) -> Option<&'static str> {
    let number = |v: &toml::Value| matches!(v, toml::Value::Float(_) | toml::Value::Integer(_));
    let ok = match t {
        Type::Number => number(v),
        Type::Integer => matches!(v, toml::Value::Integer(_)),
        Type::Bool => matches!(v, toml::Value::Boolean(_)),
        Type::Text => matches!(v, toml::Value::String(_)),
        Type::Texts => v.as_array().is_some_and(|a| a.iter().all(toml::Value::is_str)),
        Type::Numbers => v.as_array().is_some_and(|a| a.iter().all(number)),
        Type::Table(_) | Type::Kind(_) => v.is_table(),
        Type::Named(_) => v.as_table().is_some_and(|t| t.values().all(toml::Value::is_table)),
        Type::Tables(_) => v.as_array().is_some_and(|a| a.iter().all(toml::Value::is_table)),
    };
    if ok {
        return None;
    }
    Some(match t {
        Type::Number => "a number",
        Type::Integer => "an integer",
        Type::Bool => "true or false",
        Type::Text => "a string",
        Type::Texts => "an array of strings",
        Type::Numbers => "an array of numbers",
        Type::Table(_) | Type::Kind(_) => "a table",
        Type::Named(_) => "a table of named tables",
        Type::Tables(_) => "an array of tables",
    })
}

/// The values a key allows, checked in the file's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Anything of the key's type.
    Any,
    /// Finite.
    Finite,
    /// Finite and > 0.
    Positive,
    /// Finite and >= 0.
    NonNegative,
    /// In `[lo, hi]`.
    Closed(f64, f64),
    /// In `(lo, hi]`: above `lo`, at most `hi` (a mass: > 0, and bounded).
    Above(f64, f64),
    /// A whole number in `[lo, hi]`.
    Integers(i64, i64),
    /// A range that depends on other keys, in words (`"in [0, S] m, the
    /// stroke"`), checked where the key is resolved.
    Depends(&'static str),
}

/// `value` if it lies in `(lo, hi]`; `unit` completes the range in the error.
pub fn require_above(key: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, SimError> {
    if value > lo && value <= hi {
        Ok(value)
    } else {
        Err(SimError::invalid(key, value, format!("in ({lo}, {hi}] {unit}")))
    }
}

/// The value a key takes when the file does not give it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultValue {
    /// This value, in SI.
    Si(f64),
    /// This flag.
    Flag(bool),
    /// This string.
    Text(&'static str),
    /// A value that depends on other keys or on the plant, in words
    /// (`"the reference robot's HSS i"`); the resolution computes it.
    Computed(&'static str),
    /// No default: the key must be given.
    Required,
    /// Left out unless given; the words say what its absence means.
    Absent(&'static str),
}

/// One key of a table.
#[derive(Debug, Clone, Copy)]
pub struct Key {
    /// Its name in the file.
    pub name: &'static str,
    /// What it holds.
    pub kind: Type,
    /// Its unit in the file and that unit's size in SI.
    pub unit: Unit,
    /// The values it allows.
    pub range: Range,
    /// Its value when absent.
    pub default: DefaultValue,
    /// What it is, in one line.
    pub doc: &'static str,
}

impl Key {
    /// A number in `unit`.
    pub const fn number(name: &'static str, unit: Unit, range: Range, default: DefaultValue, doc: &'static str) -> Key {
        Key { name, kind: Type::Number, unit, range, default, doc }
    }

    /// A whole number.
    pub const fn integer(name: &'static str, range: Range, default: DefaultValue, doc: &'static str) -> Key {
        Key { name, kind: Type::Integer, unit: si(""), range, default, doc }
    }

    /// A flag.
    pub const fn flag(name: &'static str, default: bool, doc: &'static str) -> Key {
        Key { name, kind: Type::Bool, unit: si(""), range: Range::Any, default: DefaultValue::Flag(default), doc }
    }

    /// A string.
    pub const fn text(name: &'static str, default: DefaultValue, doc: &'static str) -> Key {
        Key { name, kind: Type::Text, unit: si(""), range: Range::Any, default, doc }
    }

    /// A list of strings.
    pub const fn texts(name: &'static str, default: DefaultValue, doc: &'static str) -> Key {
        Key { name, kind: Type::Texts, unit: si(""), range: Range::Any, default, doc }
    }

    /// A list of numbers in `unit`.
    pub const fn numbers(name: &'static str, unit: Unit, default: DefaultValue, doc: &'static str) -> Key {
        Key { name, kind: Type::Numbers, unit, range: Range::Any, default, doc }
    }

    /// A table of its own keys.
    pub const fn table(name: &'static str, spec: &'static TableSpec, doc: &'static str) -> Key {
        Key { name, kind: Type::Table(spec), unit: si(""), range: Range::Any, default: DefaultValue::Absent(""), doc }
    }

    /// A table with a `kind`.
    pub const fn kinds(name: &'static str, kinds: &'static dyn Registry, doc: &'static str) -> Key {
        Key { name, kind: Type::Kind(kinds), unit: si(""), range: Range::Any, default: DefaultValue::Absent(""), doc }
    }

    /// An array of tables.
    pub const fn tables(name: &'static str, spec: &'static TableSpec, doc: &'static str) -> Key {
        Key { name, kind: Type::Tables(spec), unit: si(""), range: Range::Any, default: DefaultValue::Absent(""), doc }
    }

    /// A table of named tables.
    pub const fn named(name: &'static str, spec: &'static TableSpec, doc: &'static str) -> Key {
        Key { name, kind: Type::Named(spec), unit: si(""), range: Range::Any, default: DefaultValue::Absent(""), doc }
    }

    /// The first clause of its description, for a table's row label:
    /// `stroke S` of `stroke S, x_p from 0 (retracted) to S`.
    pub fn label(&self) -> &'static str {
        let end = [", ", " (", ": ", "; "].iter().filter_map(|p| self.doc.find(p)).min().unwrap_or(self.doc.len());
        &self.doc[..end]
    }

    /// Whether the key holds a table or tables (written after the values).
    pub fn is_table(&self) -> bool {
        matches!(self.kind, Type::Table(_) | Type::Kind(_) | Type::Tables(_) | Type::Named(_))
    }
}

/// The keys of a table: its own, then those of shared groups (the
/// cylinder's geometry in `[axis.NAME.cylinder]` and `[axis.NAME.control.model]`).
#[derive(Debug, Clone, Copy)]
pub struct TableSpec {
    /// The table's path in the documentation (`axis.NAME.cylinder`).
    pub path: &'static str,
    /// Where every key of the table takes its default from, when that
    /// holds for all of them (the controller's model: the plant).
    pub defaults: Option<&'static str>,
    /// What it describes.
    pub doc: &'static str,
    /// Its keys, in the order the resolved scenario writes them.
    pub groups: &'static [&'static [Key]],
}

impl TableSpec {
    /// Every key, in order.
    pub fn keys(&self) -> impl Iterator<Item = &'static Key> {
        self.groups.iter().flat_map(|g| g.iter())
    }

    /// The key called `name`.
    pub fn key(&self, name: &str) -> Option<&'static Key> {
        self.keys().find(|k| k.name == name)
    }
}

/// One kind of a table with a `kind`: its name, its keys (besides the
/// `kind` itself), the second kind it may choose, and `resolve`, what
/// turns its table into the library's object.
#[derive(Debug, Clone, Copy)]
pub struct KindSpec<R: 'static> {
    /// The kind's name in the file.
    pub name: &'static str,
    /// Its keys.
    pub spec: TableSpec,
    /// A second kind chosen inside this one (`signal`, `estimator`).
    pub sub: Option<&'static dyn Registry>,
    /// Resolves a table of this kind.
    pub resolve: R,
}

/// A registry of kinds: the key that chooses (`kind`, `method`, `signal`,
/// declared as a string key with its default), and every kind in the order
/// messages list them.
#[derive(Debug, Clone, Copy)]
pub struct Kinds<R: 'static> {
    /// The key that chooses the kind.
    pub choose: Key,
    /// What the table is, in messages (`plant kind`, `signal`).
    pub what: &'static str,
    /// Every kind.
    pub kinds: &'static [KindSpec<R>],
}

impl<R> Kinds<R> {
    /// The kind called `name`.
    pub fn get(&self, name: &str) -> Option<&'static KindSpec<R>> {
        self.kinds.iter().find(|k| k.name == name)
    }
}

/// What parsing and the documentation need of a registry, whatever its
/// kinds resolve to.
pub trait Registry: Sync + std::fmt::Debug {
    /// The key that chooses the kind.
    fn choose(&'static self) -> &'static Key;
    /// What the table is, in messages.
    fn what(&self) -> &'static str;
    /// The kinds' names, in order.
    fn names(&self) -> Vec<&'static str>;
    /// The keys and the second registry of kind `name`.
    fn kind(&'static self, name: &str) -> Option<(&'static TableSpec, Option<&'static dyn Registry>)>;

    /// The names, quoted, for messages: `"robot", "actuator"`.
    fn quoted(&self) -> String {
        self.names().iter().map(|n| format!("{n:?}")).collect::<Vec<_>>().join(", ")
    }
}

impl<R: Sync + std::fmt::Debug + 'static> Registry for Kinds<R> {
    fn choose(&'static self) -> &'static Key {
        &self.choose
    }
    fn what(&self) -> &'static str {
        self.what
    }
    fn names(&self) -> Vec<&'static str> {
        self.kinds.iter().map(|k| k.name).collect()
    }
    fn kind(&'static self, name: &str) -> Option<(&'static TableSpec, Option<&'static dyn Registry>)> {
        self.get(name).map(|k| (&k.spec, k.sub))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unit_converts_to_the_shortest_decimal_that_comes_back_exactly() {
        assert_eq!(in_unit(5.0 * UM, IN_UM), 5.0);
        assert_eq!(in_unit(120e5, IN_BAR), 120.0);
        assert_eq!(in_unit(40.0 * LITRE_PER_MINUTE, IN_LPM), 40.0);
        assert_eq!(in_unit(0.3, si("m")), 0.3);
        assert!(in_unit(f64::INFINITY, IN_BAR).is_infinite());
    }
}
