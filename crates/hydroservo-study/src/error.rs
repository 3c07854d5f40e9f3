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
        // Only a float written out in full (what `Display` makes of 1e300,
        // with or without a point) is shortened: an integer that is not
        // a float's digits, as the user wrote it, stays as written.
        match token.parse::<f64>() {
            Ok(v) if token.len() > 17 && (token.contains('.') || format!("{v}") == token) => {
                out.push_str(&hydroservo::error::short(v))
            }
            _ => out.push_str(token),
        }
        rest = &tail[len..];
    }
    out.push_str(rest);
    out
}

/// The widest source line a TOML error shows \[characters\]: the parser
/// echoes the whole offending line (a megabyte for a generated one), and
/// a terminal shows some 120 columns.
const SNIPPET_WIDTH: usize = 120;

/// `text` cut to `width` characters: the middle dropped for an ellipsis.
fn cut_middle(text: &str, width: usize) -> String {
    let n = text.chars().count();
    if n <= width {
        return text.to_string();
    }
    let head: String = text.chars().take(width / 2).collect();
    let tail: String = text.chars().skip(n - width / 2).collect();
    format!("{head}…{tail}")
}

/// A TOML syntax error in `text` (from `origin`), in the parser's layout
/// (line and column, the line with carets under the error, the message),
/// with the line cut to `SNIPPET_WIDTH` characters around the error and
/// `…` where it was cut.
pub fn toml_syntax(origin: &str, text: &str, e: &toml::de::Error) -> InputError {
    let message = cut_middle(e.message().trim_end(), 4 * SNIPPET_WIDTH);
    let Some(span) = e.span() else { return InputError::Syntax(format!("{origin}: TOML parse error: {message}")) };
    let boundary = |mut i: usize| {
        i = i.min(text.len());
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let start = boundary(span.start);
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line: Vec<char> = text[line_start..line_end].trim_end_matches('\r').chars().collect();
    let number = text[..start].matches('\n').count() + 1;
    let column = text[line_start..start].chars().count();
    let width = text[start..boundary(span.end.max(start)).min(line_end)].chars().count().max(1);
    let from = if line.len() <= SNIPPET_WIDTH {
        0
    } else {
        column.saturating_sub(SNIPPET_WIDTH / 2).min(line.len() - SNIPPET_WIDTH)
    };
    let to = line.len().min(from + SNIPPET_WIDTH);
    let mut shown: String = line[from..to].iter().collect();
    if from > 0 {
        shown.insert(0, '…');
    }
    if to < line.len() {
        shown.push('…');
    }
    let caret_at = column - from.min(column) + usize::from(from > 0);
    let carets = "^".repeat(width.min(to.saturating_sub(column).max(1)));
    let gutter = " ".repeat(number.to_string().len());
    InputError::Syntax(format!(
        "{origin}: TOML parse error at line {number}, column {}\n{gutter} |\n{number} | {shown}\n{gutter} | {}{carets}\n{message}",
        column + 1,
        " ".repeat(caret_at)
    ))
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
