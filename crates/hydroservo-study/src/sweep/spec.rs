//! The sweep file: `[sweep]` with its base scenario, sample count and seed,
//! `[[sweep.vary]]` (a scenario key and its distribution) and
//! `[[sweep.limit]]` (a bound on metrics whose pass fraction the summary
//! reports).
//!
//! A vary table is read in two steps, as `document` reads a table with a
//! `kind`: `key` and `distribution` first, then the remaining parameters
//! into that distribution's own struct with `deny_unknown_fields`, so that
//! a missing or extra parameter is refused with the key it belongs to.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use hydroservo::error::short;

use crate::error::{InputError, Res, toml_syntax};

/// The file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    sweep: RawSweep,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    name: Option<String>,
    description: Option<String>,
    base: String,
    samples: i64,
    #[serde(default)]
    seed: i64,
    #[serde(default)]
    vary: Vec<toml::Table>,
    #[serde(default)]
    limit: Vec<RawLimit>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimit {
    name: String,
    metrics: Vec<String>,
    max: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Uniform {
    low: f64,
    high: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Normal {
    mean: f64,
    std: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LogNormal {
    median: f64,
    sigma: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Values {
    values: Vec<f64>,
}

/// How a key's value is chosen for each sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Distribution {
    /// Uniform on `[low, high]`.
    Uniform {
        /// Lower end, in the key's unit.
        low: f64,
        /// Upper end, in the key's unit (at least `low`).
        high: f64,
    },
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean, in the key's unit.
        mean: f64,
        /// Standard deviation, in the key's unit (at least 0).
        std: f64,
    },
    /// Log-normal: `ln x` normal with mean `ln median` and deviation `sigma`.
    LogNormal {
        /// Median, in the key's unit (above 0).
        median: f64,
        /// Standard deviation of `ln x` \[-\] (at least 0).
        sigma: f64,
    },
    /// One of `values`, each equally likely.
    Choice {
        /// The values, in the key's unit.
        values: Vec<f64>,
    },
    /// Every one of `values`: the grids form a cartesian product.
    Grid {
        /// The grid's values, in the key's unit, in order.
        values: Vec<f64>,
    },
}

/// The distribution names, for messages.
pub const DISTRIBUTIONS: &str = "uniform, normal, lognormal, choice, grid";

impl Distribution {
    /// A value inside the distribution, used to check the key up front.
    pub fn representative(&self) -> f64 {
        match self {
            Distribution::Uniform { low, high } => 0.5 * (low + high),
            Distribution::Normal { mean, .. } => *mean,
            Distribution::LogNormal { median, .. } => *median,
            Distribution::Choice { values } | Distribution::Grid { values } => values[0],
        }
    }

    /// The values that bound its draws, checked up front against the key's
    /// range, each with its name in the file: a uniform's ends, every value
    /// of a choice or grid, the centre of a normal or log-normal (which
    /// reach every value, so their ends cannot be checked).
    pub fn bounds(&self) -> Vec<(String, f64)> {
        match self {
            Distribution::Uniform { low, high } => vec![("low".into(), *low), ("high".into(), *high)],
            Distribution::Normal { mean, .. } => vec![("mean".into(), *mean)],
            Distribution::LogNormal { median, .. } => vec![("median".into(), *median)],
            Distribution::Choice { values } | Distribution::Grid { values } => {
                values.iter().enumerate().map(|(i, v)| (format!("values[{i}]"), *v)).collect()
            }
        }
    }

    /// The 1 % and 99 % quantiles of an unbounded distribution (none for
    /// a bounded one): a key's range being an interval, a quantile outside
    /// it means that at least 1 % of the draws fall outside too.
    pub fn tails(&self) -> Vec<(String, f64)> {
        // The 99 % quantile of the standard normal.
        const Z_99: f64 = 2.326_347_874_040_841;
        match self {
            Distribution::Normal { mean, std } if *std > 0.0 => vec![
                ("the 1 % quantile mean - 2.33 std".into(), mean - Z_99 * std),
                ("the 99 % quantile mean + 2.33 std".into(), mean + Z_99 * std),
            ],
            Distribution::LogNormal { median, sigma } if *sigma > 0.0 => vec![
                ("the 1 % quantile median exp(-2.33 sigma)".into(), median * (-Z_99 * sigma).exp()),
                ("the 99 % quantile median exp(2.33 sigma)".into(), median * (Z_99 * sigma).exp()),
            ],
            _ => Vec::new(),
        }
    }

    /// Whether the values are a finite set (choice, grid).
    pub fn is_discrete(&self) -> bool {
        matches!(self, Distribution::Choice { .. } | Distribution::Grid { .. })
    }
}

/// One varied key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    /// Dotted scenario key, `hss1.cylinder.bulk_modulus`.
    pub key: String,
    /// Its distribution.
    pub distribution: Distribution,
    /// The key holds an integer: drawn values are rounded.
    pub integer: bool,
}

/// A bound on metrics: a sample keeps it when its status is `ok` and every
/// metric named is at most `max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Limit {
    /// Its name, in the summary and the figures.
    pub name: String,
    /// The metric columns it bounds, by name (`hss1/whole run/rms_mm`).
    pub metrics: Vec<String>,
    /// The bound on each of them \[mm\].
    pub max: f64,
}

/// Where the base scenario comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Base {
    /// A built-in scenario.
    Preset(String),
    /// A scenario file, resolved against the sweep file's directory.
    File(std::path::PathBuf),
}

/// A parsed sweep file (its keys not yet checked against the base).
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// `sweep.name`, or the default name (the file's stem) when it gives none.
    pub name: String,
    /// `sweep.description`, empty when the file gives none.
    pub description: String,
    /// The base scenario: a preset when `sweep.base` names one, else a file.
    pub base: Base,
    /// Samples per grid point.
    pub samples_per_point: u64,
    /// `sweep.seed`, 0 by default: the seed of every sample's draws.
    pub seed: u64,
    /// The `[[sweep.vary]]` keys, in the file's order.
    pub vary: Vec<Vary>,
    /// The `[[sweep.limit]]` bounds, in the file's order.
    pub limits: Vec<Limit>,
}

impl SweepSpec {
    /// Number of grid points (1 without grids).
    pub fn grid_points(&self) -> u64 {
        self.vary
            .iter()
            .map(|v| match &v.distribution {
                Distribution::Grid { values } => values.len() as u64,
                _ => 1,
            })
            .fold(1, u64::saturating_mul)
    }

    /// Total number of samples.
    pub fn total(&self) -> u64 {
        self.samples_per_point.saturating_mul(self.grid_points())
    }
}

fn message(origin: &str, text: String) -> InputError {
    InputError::Message(format!("{origin}: {text}"))
}

fn distribution_params<T: DeserializeOwned>(table: toml::Table, origin: &str, what: &str) -> Res<T> {
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| message(origin, format!("{what}: {}", e.message())))
}

fn finite(origin: &str, what: &str, name: &str, v: f64) -> Res<()> {
    if v.is_finite() { Ok(()) } else { Err(message(origin, format!("{what}: {name} = {v} must be finite"))) }
}

/// Reads one `[[sweep.vary]]` table.
fn parse_vary(j: usize, mut table: toml::Table, origin: &str) -> Res<Vary> {
    let key = match table.remove("key") {
        Some(toml::Value::String(k)) if !k.is_empty() => k,
        Some(other) => return Err(message(origin, format!("sweep.vary[{j}].key: expected a string, found {other}"))),
        None => return Err(message(origin, format!("sweep.vary[{j}]: missing `key`"))),
    };
    let what = format!("sweep.vary[{j}] (key {key})");
    let kind = match table.remove("distribution") {
        Some(toml::Value::String(d)) => d,
        _ => return Err(message(origin, format!("{what}: `distribution` must be one of {DISTRIBUTIONS}"))),
    };
    let what = format!("{what}, distribution {kind}");
    let distribution = match kind.as_str() {
        "uniform" => {
            let p: Uniform = distribution_params(table, origin, &what)?;
            finite(origin, &what, "low", p.low)?;
            finite(origin, &what, "high", p.high)?;
            if p.low > p.high {
                return Err(message(origin, format!("{what}: low = {} > high = {}", p.low, p.high)));
            }
            // A draw is low + (high - low) u: the width must be a number.
            if !(p.high - p.low).is_finite() {
                return Err(message(
                    origin,
                    format!(
                        "{what}: low = {} and high = {} are too far apart (high - low overflows); \
                         their difference must be below 1.8e308",
                        short(p.low),
                        short(p.high)
                    ),
                ));
            }
            Distribution::Uniform { low: p.low, high: p.high }
        }
        "normal" => {
            let p: Normal = distribution_params(table, origin, &what)?;
            finite(origin, &what, "mean", p.mean)?;
            finite(origin, &what, "std", p.std)?;
            if p.std < 0.0 {
                return Err(message(origin, format!("{what}: std = {} must be >= 0", p.std)));
            }
            Distribution::Normal { mean: p.mean, std: p.std }
        }
        "lognormal" => {
            let p: LogNormal = distribution_params(table, origin, &what)?;
            finite(origin, &what, "median", p.median)?;
            finite(origin, &what, "sigma", p.sigma)?;
            if p.median <= 0.0 || p.sigma < 0.0 {
                return Err(message(
                    origin,
                    format!("{what}: needs median > 0 and sigma >= 0, found {} and {}", p.median, p.sigma),
                ));
            }
            Distribution::LogNormal { median: p.median, sigma: p.sigma }
        }
        "choice" | "grid" => {
            let p: Values = distribution_params(table, origin, &what)?;
            if p.values.is_empty() {
                return Err(message(origin, format!("{what}: `values` is empty")));
            }
            for v in &p.values {
                finite(origin, &what, "a value", *v)?;
            }
            if kind == "choice" {
                Distribution::Choice { values: p.values }
            } else {
                Distribution::Grid { values: p.values }
            }
        }
        other => {
            return Err(message(
                origin,
                format!("sweep.vary[{j}] (key {key}): unknown distribution {other:?} (one of {DISTRIBUTIONS})"),
            ));
        }
    };
    Ok(Vary { key, distribution, integer: false })
}

/// Parses sweep file `text`; `origin` names it in messages, `default_name`
/// is its name when it gives none, `dir` anchors a base scenario file.
pub fn parse(text: &str, origin: &str, default_name: &str, dir: &Path) -> Res<SweepSpec> {
    let raw: RawFile = toml::from_str(text).map_err(|e| toml_syntax(origin, text, &e))?;
    let s = raw.sweep;
    if s.samples < 1 {
        return Err(message(origin, format!("sweep.samples = {}: must be >= 1", s.samples)));
    }
    if s.seed < 0 {
        return Err(message(origin, format!("sweep.seed = {}: must be >= 0", s.seed)));
    }
    let vary = s.vary.into_iter().enumerate().map(|(j, t)| parse_vary(j, t, origin)).collect::<Res<Vec<_>>>()?;
    for (j, v) in vary.iter().enumerate() {
        if vary[..j].iter().any(|w| w.key == v.key) {
            return Err(message(origin, format!("sweep.vary: key {} is varied twice", v.key)));
        }
        if v.key == "seed" {
            return Err(message(origin, "sweep.vary: key seed is set per sample from sweep.seed".into()));
        }
    }
    for l in &s.limit {
        if !l.max.is_finite() || l.metrics.is_empty() {
            return Err(message(origin, format!("sweep.limit {:?}: needs metrics and a finite max", l.name)));
        }
    }
    let base =
        if crate::presets::get(&s.base).is_some() { Base::Preset(s.base) } else { Base::File(dir.join(&s.base)) };
    let limits = s.limit.into_iter().map(|l| Limit { name: l.name, metrics: l.metrics, max: l.max }).collect();
    let spec = SweepSpec {
        name: s.name.unwrap_or_else(|| default_name.to_string()),
        description: s.description.unwrap_or_default(),
        base,
        samples_per_point: s.samples as u64,
        seed: s.seed as u64,
        vary,
        limits,
    };
    if spec.total() > 100_000_000 {
        return Err(message(origin, format!("{} samples in all: at most 1e8", spec.total())));
    }
    Ok(spec)
}
