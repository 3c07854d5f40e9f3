//! What stops a study: bad input (a scenario, a sweep file, an output
//! directory) or a run that failed (a diverged state, an output that could
//! not be written). The command line turns them into exit codes 2 and 1;
//! Python into exceptions.

use thiserror::Error;

use hydroservo::error::SimError;

/// Bad input. Every message names what was wrong and where.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// A value outside its physical range: key, value and allowed range.
    #[error(transparent)]
    Invalid(#[from] SimError),
    /// Unreadable text, a TOML syntax error, an unknown key or a wrong type,
    /// with the line and column.
    #[error("{0}")]
    Syntax(String),
    /// Anything else that makes the input unusable, in words.
    #[error("{0}")]
    Message(String),
    /// One of the above, with where it happened (the file, the preset).
    #[error("{context}: {inner}")]
    In {
        /// The file or preset.
        context: String,
        /// What went wrong there.
        inner: Box<InputError>,
    },
}

impl InputError {
    /// `self` with `context` (a file or preset name) in front.
    pub fn within(self, context: &str) -> Self {
        InputError::In { context: context.to_string(), inner: Box::new(self) }
    }

    /// The same error with every number that is spelled out in more than
    /// 17 characters (a TOML parser's `1e300` as 301 digits) in short form.
    pub fn shortened(self) -> Self {
        match self {
            InputError::Invalid(SimError::InvalidParameter { key, value, allowed }) => {
                InputError::Invalid(SimError::InvalidParameter {
                    key: shorten_numbers(&key),
                    value: shorten_numbers(&value),
                    allowed: shorten_numbers(&allowed),
                })
            }
            InputError::Invalid(other) => InputError::Invalid(other),
            InputError::Syntax(s) => InputError::Syntax(shorten_numbers(&s)),
            InputError::Message(s) => InputError::Message(shorten_numbers(&s)),
            InputError::In { context, inner } => InputError::In { context, inner: Box::new(inner.shortened()) },
        }
    }

    /// Key, value and allowed range when a value was out of range.
    pub fn parameter(&self) -> Option<(&str, &str, &str)> {
        match self {
            InputError::Invalid(SimError::InvalidParameter { key, value, allowed }) => Some((key, value, allowed)),
            InputError::In { inner, .. } => inner.parameter(),
            _ => None,
        }
    }
}

/// `text` with each number longer than 17 characters (`1000...0`,
/// `0.000...01`, 300 digits) written in short form (`1e300`, `1e-300`).
pub fn shorten_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let mut len = tail.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(tail.len());
        // A sentence's full stop is not part of the number.
        if tail[..len].ends_with('.') && tail[..len].matches('.').count() > 1 {
            len -= 1;
        }
        let token = &tail[..len];
        match token.parse::<f64>() {
            Ok(v) if token.len() > 17 => out.push_str(&hydroservo::error::short(v)),
            _ => out.push_str(token),
        }
        rest = &tail[len..];
    }
    out.push_str(rest);
    out
}

/// Result of reading input.
pub type Res<T> = Result<T, InputError>;

/// A study that stopped.
#[derive(Debug)]
pub enum Error {
    /// Bad input (the command line's exit code 2).
    Input(anyhow::Error),
    /// A run that failed, or an output that could not be written (exit code 1).
    Run(anyhow::Error),
}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(e.into())
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Input(e) | Error::Run(e) => write!(f, "{e:#}"),
        }
    }
}

impl std::error::Error for Error {}

impl Error {
    /// The bad input this error reports, when it is an [`InputError`].
    pub fn input(&self) -> Option<&InputError> {
        match self {
            Error::Input(e) => e.downcast_ref::<InputError>(),
            Error::Run(_) => None,
        }
    }
}
