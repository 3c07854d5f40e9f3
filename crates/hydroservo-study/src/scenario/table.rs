//! One table of a scenario being resolved, read against its declared keys
//! ([`super::keys`]): a key the table does not declare, or a value of the
//! wrong type, is refused with its line and column when the table is
//! opened; each key read takes its value or its default, is checked in the
//! file's unit and returned in SI, and its value goes into the resolved
//! table, which [`Table::finish`] returns in the order of the declaration.

use hydroservo::error::{SimError, require_finite, require_in, require_non_negative, require_positive};

use super::document::{Document, Path};
use super::keys::{DefaultValue, Key, KindSpec, Kinds, Range, TableSpec, Type, expected, in_unit, type_name};
use super::spelling::distance;
use crate::error::{InputError, Res};

/// A value outside its range, as an input error.
pub fn bad(key: &str, value: impl std::fmt::Display, allowed: impl std::fmt::Display) -> InputError {
    SimError::invalid(key, value, allowed.to_string()).into()
}

/// A table being read.
pub struct Table<'d> {
    doc: &'d Document<'d>,
    path: Path,
    /// The declared keys: the kind keys first (for a table with a kind).
    keys: Vec<&'static Key>,
    given: Option<&'d toml::Table>,
    resolved: Vec<(&'static str, toml::Value)>,
    read: Vec<&'static str>,
    /// The keys that took their default, for messages that show them.
    defaulted: Vec<&'static str>,
    /// Where every default of the table comes from, when one place gives all.
    defaults: Option<&'static str>,
}

fn number(v: &toml::Value) -> f64 {
    match v {
        toml::Value::Float(x) => *x,
        toml::Value::Integer(n) => *n as f64,
        _ => f64::NAN,
    }
}

impl<'d> Table<'d> {
    /// Opens the table at `path` with `keys`; `what` names it in messages
    /// (`plant kind "robot"`). Every key given must be declared and of its
    /// type.
    pub fn open(doc: &'d Document<'d>, path: Path, keys: Vec<&'static Key>, what: &str) -> Res<Self> {
        let given = doc.table(&path);
        if let Some(t) = given {
            for (name, value) in t {
                let at = path.key(name);
                let Some(key) = keys.iter().find(|k| k.name == name) else {
                    let names: Vec<&str> = keys.iter().map(|k| k.name).collect();
                    let near = names.iter().filter(|n| distance(n, name) <= 2).min_by_key(|n| distance(n, name));
                    let hint = near.map_or(String::new(), |n| format!("; did you mean {n}?"));
                    let at_line = doc.position(&at).map_or(String::new(), |(l, c)| format!(" (line {l}, column {c})"));
                    return Err(InputError::Syntax(format!(
                        "{}: {at} is not a key of {what}{at_line}; its keys: {}{hint}",
                        doc.origin(),
                        names.join(", ")
                    )));
                };
                if let Some(want) = expected(key.kind, value) {
                    return Err(doc.located(&at, &format!("expected {want}, found {}", type_name(value))));
                }
            }
        }
        Ok(Table {
            doc,
            path,
            keys,
            given,
            resolved: Vec::new(),
            read: Vec::new(),
            defaulted: Vec::new(),
            defaults: None,
        })
    }

    /// Opens the table at `path` with the keys of `spec`.
    pub fn of(doc: &'d Document<'d>, path: Path, spec: &'static TableSpec, what: &str) -> Res<Self> {
        let table = Table::open(doc, path, spec.keys().collect(), what)?;
        Ok(Table { defaults: spec.defaults, ..table })
    }

    /// Opens the table at `path` whose keys depend on its kind (and on its
    /// second kind, if the kind has one); `default` is the kind when the
    /// table names none. Returns the table, the kind, and the name of the
    /// second kind chosen.
    pub fn of_kind<R>(
        doc: &'d Document<'d>,
        path: Path,
        kinds: &'static Kinds<R>,
        default: &str,
    ) -> Res<(Self, &'static KindSpec<R>, Option<&'static str>)> {
        let name = choose(doc, &path, kinds.choose.name, default)?;
        let kind = kinds.get(&name).ok_or_else(|| {
            unknown(&path, kinds.choose.name, &name, &kinds.kinds.iter().map(|k| k.name).collect::<Vec<_>>())
        })?;
        let mut keys = vec![&kinds.choose];
        keys.extend(kind.spec.keys());
        let mut what = format!("{} {:?}", kinds.what, kind.name);
        let mut sub_name = None;
        if let Some(sub) = kind.sub {
            let default = match sub.choose().default {
                DefaultValue::Text(t) => t,
                _ => sub.names()[0],
            };
            let chosen = choose(doc, &path, sub.choose().name, default)?;
            let names = sub.names();
            let Some(s) = names.iter().copied().find(|n| *n == chosen) else {
                return Err(unknown(&path, sub.choose().name, &chosen, &names));
            };
            let (spec, _) = sub.kind(s).expect("a registered kind has keys");
            keys.insert(1, sub.choose());
            keys.extend(spec.keys());
            what = format!("{} {s:?} of {what}", sub.what());
            sub_name = Some(s);
        }
        let mut t = Table::open(doc, path, keys, &what)?;
        t.put_text(kinds.choose.name, kind.name);
        if let (Some(sub), Some(s)) = (kind.sub, sub_name) {
            t.put_text(sub.choose().name, s);
        }
        Ok((t, kind, sub_name))
    }

    /// The document being read.
    pub fn doc(&self) -> &'d Document<'d> {
        self.doc
    }

    /// The table's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `path.name`, as messages name a key.
    pub fn key_name(&self, name: &str) -> String {
        self.path.dotted(name)
    }

    fn key(&mut self, name: &str) -> &'static Key {
        let key = self.keys.iter().copied().find(|k| k.name == name);
        let key = key.unwrap_or_else(|| panic!("{name} is not declared in [{}]", self.path));
        if !self.read.contains(&key.name) {
            self.read.push(key.name);
        }
        key
    }

    fn given(&self, name: &str) -> Option<&'d toml::Value> {
        self.given.and_then(|t| t.get(name))
    }

    /// Whether the file gives key `name`.
    pub fn has(&mut self, name: &str) -> bool {
        self.key(name);
        self.given(name).is_some()
    }

    fn put(&mut self, name: &'static str, value: toml::Value) {
        match self.resolved.iter_mut().find(|(n, _)| *n == name) {
            Some(slot) => slot.1 = value,
            None => self.resolved.push((name, value)),
        }
    }

    fn put_text(&mut self, name: &'static str, value: &str) {
        let key = self.key(name);
        self.put(key.name, toml::Value::String(value.to_string()));
    }

    /// The file's value of number `name` \[its unit\], or `default` \[SI\] in
    /// its unit; written into the resolved table either way.
    fn raw_number(&mut self, name: &str, default: f64) -> (&'static Key, f64) {
        let key = self.key(name);
        // A key read before keeps its value, as the file's would.
        let before = self.resolved.iter().find(|(n, _)| *n == key.name).map(|(_, v)| number(v));
        let v = match (before, self.given(name)) {
            (Some(v), _) => v,
            (None, Some(v)) => number(v),
            (None, None) => {
                self.defaulted.push(key.name);
                in_unit(default, key.unit)
            }
        };
        self.put(key.name, toml::Value::Float(v));
        (key, v)
    }

    /// Value `v` of number `name` as a message shows it, with where it came
    /// from when the file leaves the key out: a message never blames a
    /// value as if the user had written it.
    /// (`v` in the key's unit.)
    pub fn shown(&self, name: &str, v: f64) -> String {
        let unit = self.keys.iter().find(|k| k.name == name).map_or("", |k| k.unit.0);
        format!("{}{}", format!("{v} {unit}").trim_end(), self.note(name))
    }

    /// ` (the default, from …)` when key `name` took its default, else nothing.
    fn note(&self, name: &str) -> String {
        match self.keys.iter().find(|k| k.name == name && self.defaulted.contains(&k.name)) {
            None => String::new(),
            Some(key) => match (self.defaults, key.default) {
                (Some(from), _) | (None, DefaultValue::Computed(from)) => format!(" (the default, {from})"),
                _ => " (the default)".into(),
            },
        }
    }

    /// Number `name` outside `allowed`, its value noted as [`Table::shown`] notes it.
    pub fn bad(&self, name: &str, v: f64, allowed: impl std::fmt::Display) -> InputError {
        match self.note(name) {
            note if note.is_empty() => bad(&self.key_name(name), v, allowed),
            note => bad(&self.key_name(name), format!("{}{note}", hydroservo::error::short(v)), allowed),
        }
    }

    fn checked(&self, key: &Key, v: f64) -> Res<f64> {
        self.in_range(key, v).map_err(|e| match e {
            SimError::InvalidParameter { allowed, .. } if self.defaulted.contains(&key.name) => {
                self.bad(key.name, v, allowed)
            }
            other => other.into(),
        })
    }

    fn in_range(&self, key: &Key, v: f64) -> Result<f64, SimError> {
        let name = self.key_name(key.name);
        let unit = key.unit.0;
        let v = match key.range {
            Range::Positive => require_positive(&name, v, unit)?,
            Range::NonNegative => require_non_negative(&name, v, unit)?,
            Range::Finite => require_finite(&name, v, unit)?,
            Range::Closed(lo, hi) => require_in(&name, v, lo, hi, unit)?,
            Range::Above(lo, hi) => super::keys::require_above(&name, v, lo, hi, unit)?,
            Range::Any | Range::Depends(_) | Range::Integers(..) => v,
        };
        Ok(v * key.unit.1)
    }

    fn declared_default(key: &Key) -> f64 {
        match key.default {
            DefaultValue::Si(v) => v,
            other => panic!("{} has no fixed default ({other:?}): give it one", key.name),
        }
    }

    /// The declared default of number `name` \[SI\].
    pub fn declared(&mut self, name: &str) -> f64 {
        Table::declared_default(self.key(name))
    }

    /// Number `name` in SI: the file's value or its declared default,
    /// checked against its declared range.
    pub fn number(&mut self, name: &str) -> Res<f64> {
        let default = Table::declared_default(self.key(name));
        self.number_or(name, default)
    }

    /// Number `name` in SI, `default` \[SI\] when absent (a default that
    /// depends on other keys), checked against its declared range.
    pub fn number_or(&mut self, name: &str, default: f64) -> Res<f64> {
        let (key, v) = self.raw_number(name, default);
        self.checked(key, v)
    }

    /// Number `name` in SI, in `[lo, hi]` of its unit; `words` completes
    /// the range in the message (`"m (the stroke)"`).
    pub fn number_in(&mut self, name: &str, default: f64, lo: f64, hi: f64, words: &str) -> Res<f64> {
        let (key, v) = self.raw_number(name, default);
        Ok(require_in(&self.key_name(key.name), v, lo, hi, words)? * key.unit.1)
    }

    /// Number `name` in the file's unit, unchecked (its range depends on
    /// others: the caller checks it); `default` \[SI\].
    pub fn number_unchecked(&mut self, name: &str, default: f64) -> f64 {
        self.raw_number(name, default).1
    }

    /// Number `name` in SI if the file gives it; nothing is written otherwise.
    pub fn optional_number(&mut self, name: &str) -> Res<Option<f64>> {
        if self.given(name).is_none() {
            self.key(name);
            return Ok(None);
        }
        self.number_or(name, f64::NAN).map(Some)
    }

    /// Whole number `name`, `default` when absent, in its declared range.
    pub fn integer_or(&mut self, name: &str, default: i64) -> Res<i64> {
        let key = self.key(name);
        let n = self.given(name).and_then(toml::Value::as_integer).unwrap_or(default);
        self.put(key.name, toml::Value::Integer(n));
        if let Range::Integers(lo, hi) = key.range
            && !(lo..=hi).contains(&n)
        {
            return Err(bad(&self.key_name(key.name), n, format!("an integer in [{lo}, {hi}]")));
        }
        Ok(n)
    }

    /// Whole number `name` with its declared default.
    pub fn integer(&mut self, name: &str) -> Res<i64> {
        let default = Table::declared_default(self.key(name));
        self.integer_or(name, default as i64)
    }

    /// Flag `name`, its declared default when absent.
    pub fn flag(&mut self, name: &str) -> bool {
        let key = self.key(name);
        let default = match key.default {
            DefaultValue::Flag(b) => b,
            other => panic!("{} has no flag default ({other:?})", key.name),
        };
        let b = self.given(name).and_then(toml::Value::as_bool).unwrap_or(default);
        self.put(key.name, toml::Value::Boolean(b));
        b
    }

    /// String `name`, `default` when absent.
    pub fn text_or(&mut self, name: &str, default: &str) -> String {
        let key = self.key(name);
        let s = self.given(name).and_then(toml::Value::as_str).unwrap_or(default).to_string();
        self.put(key.name, toml::Value::String(s.clone()));
        s
    }

    /// String `name` if the file gives it.
    pub fn optional_text(&mut self, name: &str) -> Option<String> {
        self.key(name);
        self.given(name).and_then(toml::Value::as_str).map(str::to_string)
    }

    /// Writes `value` as the resolved value of string `name`.
    pub fn set_text(&mut self, name: &str, value: &str) {
        let key = self.key(name);
        self.put(key.name, toml::Value::String(value.to_string()));
    }

    /// Strings `name`, `default` when absent.
    pub fn texts_or(&mut self, name: &str, default: &[&str]) -> Vec<String> {
        let key = self.key(name);
        let v: Vec<String> = match self.given(name).and_then(toml::Value::as_array) {
            Some(a) => a.iter().filter_map(|s| s.as_str().map(str::to_string)).collect(),
            None => default.iter().map(|s| s.to_string()).collect(),
        };
        self.put(key.name, toml::Value::Array(v.iter().map(|s| toml::Value::String(s.clone())).collect()));
        v
    }

    /// Numbers `name` (in SI: the unit is 1 for the lists the file has),
    /// `default` when absent; `None` when absent without a default.
    pub fn numbers_or(&mut self, name: &str, default: Option<&[f64]>) -> Option<Vec<f64>> {
        let key = self.key(name);
        let v: Vec<f64> = match self.given(name).and_then(toml::Value::as_array) {
            Some(a) => a.iter().map(number).collect(),
            None => default?.to_vec(),
        };
        self.put(key.name, toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect()));
        Some(v)
    }

    /// Writes `value` (in the key's unit) as the resolved value of number `name`.
    pub fn set_number(&mut self, name: &str, value: f64) {
        let key = self.key(name);
        self.put(key.name, toml::Value::Float(value));
    }

    /// The named tables under `name` (`[axis.NAME]`), in the file's order,
    /// each to read and then give back to [`Table::put_named`].
    pub fn named(&mut self, name: &str) -> Res<Vec<(String, Table<'d>)>> {
        let key = self.key(name);
        let Type::Named(spec) = key.kind else { panic!("{name} is not declared as named tables") };
        let names: Vec<String> =
            self.given(name).and_then(toml::Value::as_table).map_or(Vec::new(), |t| t.keys().cloned().collect());
        let path = self.path.key(name);
        names
            .into_iter()
            .map(|n| {
                let p = path.key(&n);
                let what = format!("[{p}]");
                Ok((n, Table::of(self.doc, p, spec, &what)?))
            })
            .collect()
    }

    /// Puts read named tables back, resolved, in their order.
    pub fn put_named(&mut self, name: &str, tables: Vec<(String, Table<'_>)>) {
        let key = self.key(name);
        let mut out = toml::Table::new();
        for (n, t) in tables {
            out.insert(n, toml::Value::Table(t.finish()));
        }
        self.put(key.name, toml::Value::Table(out));
    }

    /// The sub-table `name` (declared as a table), to read and then
    /// [`Table::put_table`] back.
    pub fn table(&mut self, name: &str) -> Res<Table<'d>> {
        let key = self.key(name);
        let Type::Table(spec) = key.kind else { panic!("{name} is not declared as a table") };
        let path = self.path.key(name);
        let what = format!("[{path}]");
        Table::of(self.doc, path, spec, &what)
    }

    /// The sub-table `name` with a kind (declared with a registry), `default`
    /// its kind when it names none.
    pub fn kind_table<R>(
        &mut self,
        name: &str,
        kinds: &'static Kinds<R>,
        default: &str,
    ) -> Res<(Table<'d>, &'static KindSpec<R>, Option<&'static str>)> {
        let key = self.key(name);
        let Type::Kind(declared) = key.kind else { panic!("{name} is not declared as a table with a kind") };
        debug_assert_eq!(declared.choose().name, kinds.choose.name, "{name}: another registry than declared");
        Table::of_kind(self.doc, self.path.key(name), kinds, default)
    }

    /// The array of tables `name`, each to read and then give back to
    /// [`Table::put_tables`].
    pub fn tables(&mut self, name: &str) -> Res<Vec<Table<'d>>> {
        let key = self.key(name);
        let Type::Tables(spec) = key.kind else { panic!("{name} is not declared as an array of tables") };
        let n = self.given(name).and_then(toml::Value::as_array).map_or(0, Vec::len);
        let path = self.path.key(name);
        (0..n).map(|i| Table::of(self.doc, path.index(i), spec, &format!("[[{path}]]"))).collect()
    }

    /// Puts a read sub-table back, resolved.
    pub fn put_table(&mut self, name: &str, table: Table<'_>) {
        let key = self.key(name);
        self.put(key.name, toml::Value::Table(table.finish()));
    }

    /// Puts a resolved sub-table back.
    pub fn put_resolved(&mut self, name: &str, table: toml::Table) {
        let key = self.key(name);
        self.put(key.name, toml::Value::Table(table));
    }

    /// Puts read tables back as an array, resolved.
    pub fn put_tables(&mut self, name: &str, tables: Vec<Table<'_>>) {
        let key = self.key(name);
        self.put(key.name, toml::Value::Array(tables.into_iter().map(|t| toml::Value::Table(t.finish())).collect()));
    }

    /// The resolved table: every value read or defaulted, in the order of
    /// the declaration.
    pub fn finish(self) -> toml::Table {
        // A declared key that resolution never reads is a declaration
        // without its physics.
        if let Some(k) = self.keys.iter().find(|k| !self.read.contains(&k.name)) {
            debug_assert!(false, "{} is declared in [{}] but never read", k.name, self.path);
        }
        let mut out = toml::Table::new();
        for key in &self.keys {
            if let Some((_, v)) = self.resolved.iter().find(|(n, _)| *n == key.name) {
                out.insert(key.name.to_string(), v.clone());
            }
        }
        out
    }
}

/// The kind the table at `path` names under `key` (a string), `default`
/// when it names none.
fn choose(doc: &Document, path: &Path, key: &str, default: &str) -> Res<String> {
    let at = path.key(key);
    match doc.value(&at) {
        None => Ok(default.to_string()),
        Some(toml::Value::String(s)) => Ok(s.clone()),
        Some(other) => Err(doc.located(&at, &format!("expected a string, found {}", type_name(other)))),
    }
}

/// A kind that is not registered, with the registered ones.
fn unknown(path: &Path, key: &str, name: &str, names: &[&str]) -> InputError {
    let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
    bad(&path.key(key).to_string(), format!("{name:?}"), format!("one of {}", quoted.join(", ")))
}
