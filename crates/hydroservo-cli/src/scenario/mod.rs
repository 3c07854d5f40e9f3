//! Scenario files: TOML text → raw structs → a validated [`Scenario`].
//!
//! - [`raw`]: the schema, every key optional (syntax, types, key names);
//! - [`document`]: tables with a `kind`, read at their path with positions;
//! - [`resolve`]: the one place where defaults are filled, units converted
//!   and every range checked, with the key, the value and the allowed range
//!   in the message; it also returns the fully resolved raw scenario, every
//!   default written out, which `run` saves as `scenario.toml` and accepts
//!   as is;
//! - [`control`]: the control kinds, each a raw table designed into a
//!   library controller (the gains come from the library's design
//!   functions, so a library user gets the same gains).
//!
//! Units are SI unless the key names another (`supply_pressure_bar`,
//! `rated_flow_lpm`, `phi_deg`, `position_noise_um`, `filter_cutoff_hz`).

pub mod control;
pub mod document;
pub mod raw;
pub mod resolve;

use std::fs;
use std::path::Path;

use thiserror::Error;

use hydroservo::error::SimError;
use hydroservo::plant::AnyPlant;
use hydroservo::sensing::SensorModel;
use hydroservo::sim::closed_loop::{Axis, SimConfig};
use hydroservo::sim::metrics::Window;

use crate::presets;
pub use raw::{RawScenario, to_toml};

/// Bad input: exit code 2. Every message names what was wrong and where.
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

/// One controlled cylinder of a scenario.
#[derive(Debug, Clone)]
pub struct AxisSpec {
    /// Its name in the file and the outputs: `hss1`, `hss2`.
    pub name: String,
    /// Control law and reference.
    pub axis: Axis,
    /// Piston position at t = 0 [m].
    pub initial_position: f64,
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Identifier (file stem or preset name).
    pub name: String,
    /// One line on what it shows.
    pub description: String,
    /// The plant.
    pub plant: AnyPlant,
    /// One per cylinder, in the plant's order.
    pub axes: Vec<AxisSpec>,
    /// Sensor model.
    pub sensors: SensorModel,
    /// Timing and numerics.
    pub config: SimConfig,
    /// `trajectory.csv` gets a row every this many samples, and the last;
    /// the metrics see every sample.
    pub record_every: usize,
    /// Windows for the error metrics, `whole run` first.
    pub windows: Vec<(String, Window)>,
    /// The scenario with every default written out.
    pub resolved: RawScenario,
    /// Legal but suspicious choices, printed on stderr by `run`.
    pub warnings: Vec<String>,
}

/// Parses and validates scenario `text`; `origin` names it in messages,
/// `default_name` is its name when the text gives none, `base_dir` anchors
/// relative paths (CSV signals).
pub fn from_text(text: &str, origin: &str, default_name: &str, base_dir: &Path) -> Res<Scenario> {
    let raw: RawScenario =
        toml::from_str(text).map_err(|e| InputError::Syntax(format!("{origin}: {e}")).shortened())?;
    let doc = document::Document::parse(text, origin).map_err(InputError::shortened)?;
    resolve::resolve(raw, &doc, default_name, base_dir).map_err(|e| match e {
        InputError::Syntax(_) => e.shortened(),
        other => other.within(origin).shortened(),
    })
}

/// Reads and validates a scenario file.
pub fn load_file(path: &Path) -> Res<Scenario> {
    let text = fs::read_to_string(path)
        .map_err(|e| InputError::Message(format!("cannot read scenario file {}: {e}", path.display())))?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("scenario");
    let base = path.parent().unwrap_or(Path::new("."));
    from_text(&text, &path.display().to_string(), stem, base)
}

/// Reads and validates a built-in scenario.
pub fn load_preset(name: &str) -> Res<Scenario> {
    let text = presets::get(name)
        .ok_or_else(|| InputError::Message(format!("no preset named {name:?} (presets: {})", presets::names())))?;
    from_text(text, &format!("preset {name}"), name, Path::new("."))
}

/// Reads a scenario from a file or a preset, whichever is given.
pub fn load(file: Option<&Path>, preset: Option<&str>) -> Res<Scenario> {
    match (file, preset) {
        (Some(path), None) => load_file(path),
        (None, Some(name)) => load_preset(name),
        _ => Err(InputError::Message("give a scenario file or --preset NAME (see `hydroservo list`)".into())),
    }
}

/// The `description` of scenario text, without validating the rest.
pub fn description(text: &str, origin: &str) -> Res<String> {
    let raw: RawScenario = toml::from_str(text).map_err(|e| InputError::Syntax(format!("{origin}: {e}")))?;
    Ok(raw.description.unwrap_or_default())
}
