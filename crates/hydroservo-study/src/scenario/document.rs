//! A scenario document with the position of every key: tables with a
//! `kind` are deserialized at their path into the kind's own struct, and
//! their errors keep the line and column of the offending key.
//!
//! (Serde's internally tagged enums would lose the positions and do not
//! work with `deny_unknown_fields`, hence the two steps: read `kind`, then
//! deserialize the table into the kind's struct.)

use serde::de::DeserializeOwned;
use toml::Spanned;
use toml::de::{DeTable, DeValue, ValueDeserializer};

use crate::error::InputError;

/// A parsed scenario text.
pub struct Document<'t> {
    text: &'t str,
    origin: String,
    root: Spanned<DeTable<'t>>,
}

impl<'t> Document<'t> {
    /// Parses `text`; `origin` (a path, `preset NAME`) starts every message.
    pub fn parse(text: &'t str, origin: &str) -> Result<Self, InputError> {
        let root = DeTable::parse(text).map_err(|e| InputError::Syntax(format!("{origin}: {e}")))?;
        Ok(Document { text, origin: origin.to_string(), root })
    }

    /// Where the text came from.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    fn value(&self, path: &str) -> Option<&Spanned<DeValue<'t>>> {
        let mut parts = path.split('.');
        let mut value = self.root.get_ref().get(parts.next()?)?;
        for part in parts {
            value = value.get_ref().as_table()?.get(part)?;
        }
        Some(value)
    }

    /// The string at `path.key`, or `None` when absent; another type is an error.
    pub fn string(&self, path: &str, key: &str) -> Result<Option<String>, InputError> {
        let full = format!("{path}.{key}");
        match self.value(&full) {
            None => Ok(None),
            Some(v) => match v.get_ref().as_str() {
                Some(s) => Ok(Some(s.to_string())),
                None => Err(self.located(&full, v.span(), &format!("a string, found {}", v.get_ref().type_str()))),
            },
        }
    }

    /// The table at `path` deserialized into `T` (its default when the
    /// table is absent). `what` names the table's kind in errors
    /// (`control kind "flsc"`).
    pub fn table<T: DeserializeOwned + Default>(&self, path: &str, what: &str) -> Result<T, InputError> {
        let Some(value) = self.value(path) else { return Ok(T::default()) };
        T::deserialize(ValueDeserializer::from(value.clone())).map_err(|mut e| {
            let key = e.span().map(|s| self.text[s].trim_matches(|c| c == '"' || c == '\'').to_string());
            let unknown = e.message().starts_with("unknown field");
            e.set_input(Some(self.text));
            match key {
                Some(k) if unknown => {
                    InputError::Syntax(format!("{}: {path}.{k} is not a key of {what}: {e}", self.origin))
                }
                _ => InputError::Syntax(format!("{}: in [{path}] ({what}): {e}", self.origin)),
            }
        })
    }

    fn located(&self, key: &str, span: std::ops::Range<usize>, expected: &str) -> InputError {
        let (line, column) = line_column(self.text, span.start);
        InputError::Syntax(format!("{}: {key} at line {line}, column {column}: expected {expected}", self.origin))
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
}
