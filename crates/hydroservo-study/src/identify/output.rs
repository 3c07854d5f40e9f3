//! `identify.json` and `fitted.toml`: what a fit found, and the base
//! scenario with its estimates, staged for a commit all or none.

use std::path::Path;

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::experiment::{AxisSeries, Experiment};
use super::stats::Finding;
use crate::staging::Staged;

/// One fitted key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// Dotted key.
    pub key: String,
    /// Its unit in the scenario file.
    pub unit: String,
    /// The base's value, the initial guess.
    pub initial: f64,
    /// The estimate.
    pub estimate: f64,
    /// Its standard error (first order in the log scale: estimate times sd of ln p).
    pub std_error: f64,
    /// Lower end of the 95 % interval.
    pub ci95_low: f64,
    /// Upper end of the 95 % interval.
    pub ci95_high: f64,
    /// The fit's lower bound.
    pub low: f64,
    /// The fit's upper bound.
    pub high: f64,
    /// Whether the estimate ended on a bound.
    pub at_bound: bool,
    /// Whether the experiment identifies it: off its bounds and with no finding.
    pub identified: bool,
}

/// The correlations of the estimates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    /// Rows and columns, in the order of `parameters`.
    pub keys: Vec<String>,
    /// `rho_ij`; NaN (null) where the information matrix is singular.
    pub matrix: Vec<Vec<f64>>,
}

/// The RMS of one signal's residuals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalRms {
    /// The log's column: `x1`, `pA2`.
    pub signal: String,
    /// SI: `m`, `Pa`.
    pub unit: String,
    /// With the initial guesses.
    pub rms_initial: f64,
    /// With the estimates.
    pub rms_fitted: f64,
}

/// The prediction error on a log held out from the fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Validation {
    /// The held-out log.
    pub log: String,
    /// Per signal, with the initial guesses and with the estimates.
    pub signals: Vec<SignalRms>,
}

/// `identify.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identification {
    /// The base scenario file.
    pub base: String,
    /// The logs fitted.
    pub logs: Vec<String>,
    /// The fitted keys.
    pub parameters: Vec<Parameter>,
    /// Their correlations.
    pub correlation: Correlation,
    /// Per signal, the residual RMS before and after (position offsets per segment removed where the start position is not fitted).
    pub signals: Vec<SignalRms>,
    /// Segment length \[s\].
    pub segment_s: f64,
    /// Number of segments.
    pub segments: usize,
    /// Whether each segment's start state (velocity, pressures, position) was fitted too.
    pub free_starts: bool,
    /// Number of weighted residuals.
    pub residuals: usize,
    /// Residual variance s^2 of the weighted residuals (1 when the weights are the noise).
    pub residual_variance: f64,
    /// Position standard deviation of the weights \[m\].
    pub position_sigma: f64,
    /// Pressure standard deviation of the weights \[Pa\].
    pub pressure_sigma: f64,
    /// Levenberg-Marquardt iterations (Jacobians).
    pub iterations: usize,
    /// Residual evaluations (replays of every segment).
    pub evaluations: usize,
    /// Whether a tolerance ended the fit.
    pub converged: bool,
    /// Wall time of the whole identification \[s\].
    pub wall_time_s: f64,
    /// The keys this experiment does not identify, and why.
    pub not_identifiable: Vec<Finding>,
    /// The prediction error on a held-out log, where one was given.
    pub validation: Option<Validation>,
    /// The logs' warnings.
    pub warnings: Vec<String>,
}

/// A finished fit: `identify.json`'s content, `fitted.toml`'s text, and
/// the series the page draws.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// What `identify.json` holds.
    pub result: Identification,
    /// The base scenario file with the estimates.
    pub fitted_toml: String,
    /// The logs and segments.
    pub experiment: Experiment,
    /// The replay with the initial guesses, per log and axis.
    pub initial: Vec<Vec<AxisSeries>>,
    /// The replay with the estimates.
    pub fitted: Vec<Vec<AxisSeries>>,
}

/// Stages `identify.json` and `fitted.toml` in `out`.
pub fn stage(staged: &mut Staged, out: &Path, outcome: &Outcome) -> Result<()> {
    let json = serde_json::to_string_pretty(&outcome.result)?;
    staged.write(&out.join("identify.json"), format!("{json}\n").as_bytes())?;
    let header = format!(
        "# {} with the estimates of hydroservo identify ({}).\n",
        outcome.result.base,
        outcome.result.parameters.iter().map(|p| p.key.as_str()).collect::<Vec<_>>().join(", ")
    );
    staged.write(&out.join("fitted.toml"), format!("{header}{}", outcome.fitted_toml).as_bytes())?;
    Ok(())
}
