//! A sweep ready to run: the parsed file, its base scenario as a TOML
//! table, every varied key checked against the base, and the metric
//! columns.
//!
//! A key is checked by setting it on the base and resolving (`check`):
//! an unknown key or a wrong type fails there with the scenario's own
//! message, a distribution reaching outside the key's range with that
//! range. It must then hold a number in the resolved scenario (every
//! default is written out there), an integer key (`integrator.substeps`)
//! taking rounded draws.

mod check;

use std::fs;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::draw::{get_key, set_key, toml_value};
use super::spec::{self, Base, SweepSpec};
use crate::error::{InputError, Res, toml_syntax};
use crate::presets;
use crate::scenario::{self, Scenario};

/// The statistic of a metric column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stat {
    /// RMS of the tracking error \[mm\].
    RmsMm,
    /// Maximum of |e| \[mm\].
    MaxAbsMm,
}

impl Stat {
    /// The column suffix, as in `metrics.json`.
    pub fn suffix(self) -> &'static str {
        match self {
            Stat::RmsMm => "rms_mm",
            Stat::MaxAbsMm => "max_abs_mm",
        }
    }

    /// In figure labels.
    pub fn label(self) -> &'static str {
        match self {
            Stat::RmsMm => "RMS e [mm]",
            Stat::MaxAbsMm => "max |e| [mm]",
        }
    }
}

/// One metric column: an axis's statistic in a metrics window.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Metric {
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// The metrics window's name, e.g. `whole run`.
    pub window: String,
    /// The statistic of the axis's error over the window.
    pub stat: Stat,
}

impl Metric {
    /// The column name, `hss1/last period/max_abs_mm`.
    pub fn name(&self) -> String {
        format!("{}/{}/{}", self.axis, self.window, self.stat.suffix())
    }
}

/// A checked sweep.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The parsed sweep file, each varied key's `integer` read from the base.
    pub spec: SweepSpec,
    /// The base scenario's text as a table, which each sample edits.
    pub base_table: toml::Table,
    /// The base scenario's name and where its relative paths start.
    pub base_name: String,
    /// The directory the base scenario's relative paths start from: its
    /// file's, or `.` for a preset.
    pub base_dir: PathBuf,
    /// The columns after the varied keys, windows outer, axes, statistics inner.
    pub metrics: Vec<Metric>,
    /// Hash of the sweep and base texts: shards of one sweep share it.
    pub fingerprint: String,
    /// The base scenario's axes, in the plant's order: two warning columns
    /// of `samples.csv` each.
    pub axes: Vec<String>,
    /// The unit each varied key is written in, in the sweep's order (`Pa`,
    /// `bar`, `kg`; empty for none), from the key's declaration.
    pub units: Vec<String>,
    /// Legal but suspicious choices (a key without effect, a distribution
    /// partly outside its key's range), said when the sweep starts.
    pub warnings: Vec<String>,
}

/// FNV-1a, 64 bits: a stable hash for telling sweeps apart.
fn fnv1a(parts: &[&str]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for b in part.bytes().chain([0xff]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

fn bad(origin: &str, text: String) -> InputError {
    InputError::Message(format!("{origin}: {text}"))
}

/// The sweep file's text, origin, default name and directory: from a file
/// or a built-in sweep.
pub fn load_text(file: Option<&Path>, preset: Option<&str>) -> Res<(String, String, String, PathBuf)> {
    match (file, preset) {
        (Some(path), None) => {
            let text = fs::read_to_string(path)
                .map_err(|e| InputError::Message(format!("cannot read sweep file {}: {e}", path.display())))?;
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("sweep").to_string();
            let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
            Ok((text, path.display().to_string(), stem, dir))
        }
        (None, Some(name)) => {
            let text = super::presets::get(name).ok_or_else(|| {
                InputError::Message(format!("no built-in sweep named {name:?} (sweeps: {})", super::presets::names()))
            })?;
            Ok((text.to_string(), format!("sweep {name}"), name.to_string(), PathBuf::from(".")))
        }
        _ => Err(InputError::Message("give a sweep file or --preset NAME".into())),
    }
}

/// Parses and checks sweep `text`.
pub fn prepare(text: &str, origin: &str, default_name: &str, dir: &Path) -> Res<Plan> {
    let mut spec = spec::parse(text, origin, default_name, dir)?;
    let (base_text, base_origin, base_name, base_dir) = match &spec.base {
        Base::Preset(name) => {
            let t = presets::get(name).expect("parse keeps only known presets");
            (t.to_string(), format!("preset {name}"), name.clone(), PathBuf::from("."))
        }
        Base::File(path) => {
            let t = fs::read_to_string(path).map_err(|e| {
                bad(
                    origin,
                    format!("sweep.base: cannot read scenario file {}: {e} (nor is it a preset)", path.display()),
                )
            })?;
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("scenario").to_string();
            (t, path.display().to_string(), stem, path.parent().unwrap_or(Path::new(".")).to_path_buf())
        }
    };
    let base = scenario::from_text(&base_text, &base_origin, &base_name, &base_dir)?;
    let base_table: toml::Table = toml::from_str(&base_text).map_err(|e| toml_syntax(&base_origin, &base_text, &e))?;
    let checked = check::Base { table: &base_table, resolved: &base.resolved, name: &base_name, dir: &base_dir };
    let mut warnings = Vec::new();
    for v in &mut spec.vary {
        v.integer = matches!(get_key(&base.resolved, &v.key), Some(toml::Value::Integer(_)));
        let found = check::vary_key(v, &checked).map_err(|e| bad(origin, format!("sweep.vary key {}: {e}", v.key)))?;
        warnings.extend(found);
    }
    let metrics = metric_columns(&base);
    for l in &spec.limits {
        if let Some(m) = l.metrics.iter().find(|m| !metrics.iter().any(|c| &c.name() == *m)) {
            let names: Vec<String> = metrics.iter().map(Metric::name).collect();
            return Err(bad(
                origin,
                format!("sweep.limit {:?}: no metric {m:?} (metrics: {})", l.name, names.join(", ")),
            ));
        }
    }
    let fingerprint = format!("{:016x}", fnv1a(&[text, &base_text]));
    let axes = base.axes.iter().map(|a| a.name.clone()).collect();
    let units = spec
        .vary
        .iter()
        .map(|v| scenario::lookup::declared_key(&base.resolved, &v.key).map_or("", |k| k.unit.0).to_string())
        .collect();
    Ok(Plan { spec, base_table, base_name, base_dir, metrics, fingerprint, axes, units, warnings })
}

/// The metric columns of a scenario, in `metrics.json`'s order.
fn metric_columns(s: &Scenario) -> Vec<Metric> {
    let mut out = Vec::new();
    for (window, _) in &s.windows {
        for axis in &s.axes {
            for stat in [Stat::RmsMm, Stat::MaxAbsMm] {
                out.push(Metric { axis: axis.name.clone(), window: window.clone(), stat });
            }
        }
    }
    out
}

impl Plan {
    /// The limits a sample's metric columns break, in words
    /// (`limit "tight": hss1/whole run/rms_mm = 1.2 > 1`); a metric with no
    /// value (NaN) does not keep its bound, as in the summary.
    pub fn broken_limits(&self, metrics: &[f64]) -> Vec<String> {
        let mut out = Vec::new();
        for l in &self.spec.limits {
            for name in &l.metrics {
                let Some(k) = self.metrics.iter().position(|m| &m.name() == name) else { continue };
                let v = metrics[k];
                if v.is_nan() || v > l.max {
                    out.push(format!("breaks the limit {:?}: {name} = {v} > {}", l.name, l.max));
                }
            }
        }
        out
    }

    /// The scenario text of a sample: the base with the sample's noise seed
    /// and values set.
    pub fn sample_text(&self, draw: &super::draw::Draw) -> Result<String, String> {
        let mut table = self.base_table.clone();
        set_key(&mut table, "seed", toml::Value::Integer(draw.noise_seed as i64))?;
        for (v, x) in self.spec.vary.iter().zip(&draw.values) {
            set_key(&mut table, &v.key, toml_value(*x, v.integer))?;
        }
        toml::to_string(&table).map_err(|e| e.to_string())
    }
}
