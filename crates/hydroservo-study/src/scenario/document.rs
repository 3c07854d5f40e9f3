//! A scenario text with the position of every key: the values as TOML
//! gives them, and for each key the line and column where it stands, so
//! that an unknown key or a wrong type is reported where it is.
//!
//! The text is parsed twice: once into plain values (`toml::Table`), once
//! into the spanned tree (`toml::de::DeTable`) that only locates keys.

use std::fmt;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{InputError, toml_syntax};

/// One step of a path into the document: a key, or an index into an
/// array of tables.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// A key of a table.
    Key(String),
    /// An element of an array of tables.
    Index(usize),
}

/// Where a value sits: `hss1.cylinder.stroke`, `metrics.windows[1].start`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Path(pub Vec<Step>);

impl Path {
    /// The path of a top-level key.
    pub fn root() -> Path {
        Path(Vec::new())
    }

    /// This path with key `name` added.
    pub fn key(&self, name: &str) -> Path {
        let mut p = self.clone();
        p.0.push(Step::Key(name.to_string()));
        p
    }

    /// This path with index `i` added.
    pub fn index(&self, i: usize) -> Path {
        let mut p = self.clone();
        p.0.push(Step::Index(i));
        p
    }

    /// `self.name` as text, without a leading dot at the top.
    pub fn dotted(&self, name: &str) -> String {
        if self.0.is_empty() { name.to_string() } else { format!("{self}.{name}") }
    }
}

impl fmt::Display for Path {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, step) in self.0.iter().enumerate() {
            match step {
                Step::Key(name) if k == 0 => write!(f, "{name}")?,
                Step::Key(name) => write!(f, ".{name}")?,
                Step::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

/// A parsed scenario text.
pub struct Document<'t> {
    text: &'t str,
    origin: String,
    values: toml::Table,
    spans: Spanned<DeTable<'t>>,
}

impl<'t> Document<'t> {
    /// Parses `text`; `origin` (a path, `preset NAME`) starts every message.
    /// A syntax error names its line and column.
    pub fn parse(text: &'t str, origin: &str) -> Result<Self, InputError> {
        let values: toml::Table = toml::from_str(text).map_err(|e| toml_syntax(origin, text, &e).shortened())?;
        let spans = DeTable::parse(text).map_err(|e| toml_syntax(origin, text, &e))?;
        Ok(Document { text, origin: origin.to_string(), values, spans })
    }

    /// Where the text came from.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The value at `path`, if the text gives one.
    pub fn value(&self, path: &Path) -> Option<&toml::Value> {
        let mut steps = path.0.iter();
        let Some(Step::Key(first)) = steps.next() else { return None };
        let mut v = self.values.get(first)?;
        for step in steps {
            v = match step {
                Step::Key(k) => v.as_table()?.get(k)?,
                Step::Index(i) => v.as_array()?.get(*i)?,
            };
        }
        Some(v)
    }

    /// The table at `path`, if the text gives one there.
    pub fn table(&self, path: &Path) -> Option<&toml::Table> {
        if path.0.is_empty() {
            return Some(&self.values);
        }
        self.value(path)?.as_table()
    }

    /// 1-based line and column of the key at `path` (of its value for an
    /// element of an array).
    pub fn position(&self, path: &Path) -> Option<(usize, usize)> {
        let mut table: &DeTable = self.spans.get_ref();
        let mut start = None;
        let mut value: Option<&Spanned<DeValue>> = None;
        for step in &path.0 {
            match step {
                Step::Key(k) => {
                    if let Some(v) = value {
                        table = v.get_ref().as_table()?;
                    }
                    let (key, v) = table.get_key_value(k.as_str())?;
                    start = Some(key.span().start);
                    value = Some(v);
                }
                Step::Index(i) => {
                    let v = value?.get_ref().as_array()?.get(*i)?;
                    start = Some(v.span().start);
                    value = Some(v);
                }
            }
        }
        start.map(|s| line_column(self.text, s))
    }

    /// `{origin}: {path}` at its line and column, then `what`.
    pub fn located(&self, path: &Path, what: &str) -> InputError {
        let at = match self.position(path) {
            Some((line, column)) => format!(" at line {line}, column {column}"),
            None => String::new(),
        };
        InputError::Syntax(format!("{}: {path}{at}: {what}", self.origin))
    }
}

/// 1-based line and column of byte `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_count_from_one() {
        assert_eq!(line_column("a = 1\nbb = 2\n", 0), (1, 1));
        assert_eq!(line_column("a = 1\nbb = 2\n", 7), (2, 2));
    }

    #[test]
    fn keys_are_located_in_tables_and_arrays_of_tables() {
        let text = "duration = 1.0\n[hss1.cylinder]\nstroke = 0.3\n[[metrics.windows]]\nstart = 0.5\n[[metrics.windows]]\n  end = 2.0\n";
        let d = Document::parse(text, "t").unwrap();
        assert_eq!(d.position(&Path::root().key("duration")), Some((1, 1)));
        assert_eq!(d.position(&Path::root().key("hss1").key("cylinder").key("stroke")), Some((3, 1)));
        let w1 = Path::root().key("metrics").key("windows").index(1);
        assert_eq!(d.position(&w1.key("end")), Some((7, 3)));
        assert_eq!(w1.key("end").to_string(), "metrics.windows[1].end");
        assert_eq!(d.value(&w1.key("end")).and_then(toml::Value::as_float), Some(2.0));
        assert!(d.position(&Path::root().key("nothing")).is_none());
    }
}
