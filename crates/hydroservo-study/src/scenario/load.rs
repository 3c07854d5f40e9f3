//! Reading a scenario: from text, a file or a built-in preset.

use std::fs;
use std::path::Path;

use super::document::Document;
use super::resolve::resolve;
use super::validated::Scenario;
use crate::error::{InputError, Res, toml_syntax};
use crate::presets;

/// Parses and validates scenario `text`; `origin` names it in messages,
/// `default_name` is its name when the text gives none, `base_dir` anchors
/// relative paths (CSV signals).
pub fn from_text(text: &str, origin: &str, default_name: &str, base_dir: &Path) -> Res<Scenario> {
    let doc = Document::parse(text, origin).map_err(InputError::shortened)?;
    resolve(&doc, default_name, base_dir).map_err(|e| match e {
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
    let raw: toml::Table = toml::from_str(text).map_err(|e| toml_syntax(origin, text, &e))?;
    Ok(raw.get("description").and_then(toml::Value::as_str).unwrap_or_default().to_string())
}

/// Writes the resolved scenario as TOML.
pub fn to_toml(resolved: &toml::Table) -> String {
    let body = toml::to_string(resolved).expect("a scenario of plain numbers, strings and tables serialises");
    format!("# Resolved hydroservo scenario: every default written out.\n{body}")
}
