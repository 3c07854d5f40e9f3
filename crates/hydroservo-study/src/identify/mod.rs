//! `hydroservo identify`: a drive's parameters from measured data.
//!
//! The base scenario describes the rig; its values of the fitted keys are
//! the initial guesses. The logged commands are replayed through the
//! plant in segments from the measured state ([`experiment`]: multiple
//! shooting, output error), the weighted residuals are minimised by
//! Levenberg-Marquardt on the keys' logarithms within their bounds
//! ([`lm`]), and the information matrix at the optimum gives the standard
//! errors, intervals, correlations and the keys this experiment cannot
//! identify ([`stats`]). [`log`] reads the logs, [`keys`] sets the keys in
//! the scenario, [`output`] holds `identify.json` and stages the files,
//! [`synthetic`] makes a rig's log from a run, for experiments.
//!
//! **Segment length.** Unless given, the longest of [`SEGMENT_LADDER_S`]
//! whose replay with the initial guesses stays within
//! [`ALLOWED_DRIFT_FRACTION`] of each axis's stroke of the log: long
//! enough that the segments carry the slow effects (flow gain, friction),
//! short enough that a 20-30 % wrong guess keeps the replay near the
//! measured operating point (a linearisation LM can follow).
//!
//! Modules import one way: `log`, `keys`, `lm`, `stats` ← `experiment` ←
//! `output`, `synthetic` ← this module.

pub mod experiment;
pub mod keys;
pub mod lm;
pub mod log;
pub mod output;
pub mod stats;
pub mod synthetic;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;

use crate::error::Error;
use crate::progress::Progress;
use crate::scenario::{self, Scenario};
use experiment::{AxisSeries, Experiment, Weights};
use keys::{FitKey, Model};
pub use output::Outcome;
use output::{Identification, Parameter, SignalRms, Validation};

/// Largest start correction, in `experiment::START_UNITS` (0.1 m/s, 100 bar, 1 mm).
pub const MAX_START_CORRECTION: f64 = 100.0;

/// Candidate segment lengths \[s\], longest first.
pub const SEGMENT_LADDER_S: [f64; 9] = [8.0, 4.0, 2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02];

/// The drift a segment's replay with the initial guesses may reach, as a
/// share of the axis's stroke.
pub const ALLOWED_DRIFT_FRACTION: f64 = 0.05;

/// What to fit, to what, and how.
#[derive(Debug, Clone, Default)]
pub struct Request {
    /// The base scenario file.
    pub base: PathBuf,
    /// The logs fitted together.
    pub data: Vec<PathBuf>,
    /// `--fit` items: `KEY` or `KEY=LOW..HIGH`, comma-separated lists allowed.
    pub fit: Vec<String>,
    /// A log held out from the fit, for the prediction error.
    pub validate: Option<PathBuf>,
    /// Segment length \[s\]; `None` chooses it by the drift.
    pub segment_s: Option<f64>,
    /// Position standard deviation \[m\] instead of the scenario's `[measurement]`.
    pub position_sigma: Option<f64>,
    /// Pressure standard deviation \[Pa\] instead of the scenario's `[measurement]`.
    pub pressure_sigma: Option<f64>,
    /// Samples either side of a segment's start its state is estimated
    /// from; `None`: `NOISY_START_HALF_WIDTH` with the laboratory's
    /// sensors, 0 with ideal ones.
    pub start_half_width: Option<usize>,
    /// Whether each segment's start state (velocity, pressures, position) is fitted;
    /// `None`: with the laboratory's sensors, where the pressures are logged.
    pub free_starts: Option<bool>,
    /// Most Levenberg-Marquardt iterations; `None` for the default.
    pub max_iterations: Option<usize>,
}

fn input(msg: String) -> Error {
    Error::Input(anyhow!(msg))
}

/// Runs the fit of `request`, reporting its iterations to `progress`.
pub fn identify(request: &Request, progress: &dyn Progress) -> Result<Outcome, Error> {
    let started = Instant::now();
    let base = scenario::load_file(&request.base)?;
    let text = std::fs::read_to_string(&request.base)
        .map_err(|e| input(format!("cannot read scenario file {}: {e}", request.base.display())))?;
    let dir = request.base.parent().unwrap_or(Path::new(".")).to_path_buf();
    let model = Model::new(&text, &request.base.display().to_string(), &base, &dir)?;
    let keys = keys::parse_fit(&request.fit, &base)?;
    if request.data.is_empty() {
        return Err(input("give at least one log: --data LOG.csv".into()));
    }
    let axes = base.axes.len();
    let mut logs = Vec::new();
    let mut warnings = Vec::new();
    for path in &request.data {
        let l = log::read_log(path, axes, base.config.sample_rate)?;
        warnings.extend(l.warnings.iter().cloned());
        logs.push(l);
    }
    for w in &warnings {
        progress.warn(w);
    }
    let mut weights = Weights::of(&base);
    if let Some(p) = request.position_sigma {
        weights.position = p;
    }
    if let Some(p) = request.pressure_sigma {
        weights.pressure = p;
    }
    if !(weights.position > 0.0 && weights.pressure > 0.0) {
        return Err(input(format!(
            "the standard deviations must be > 0: position {} m, pressure {} Pa",
            weights.position, weights.pressure
        )));
    }
    let half_width = request.start_half_width.unwrap_or(match base.sensors {
        hydroservo::sensing::SensorModel::Ideal => 0,
        hydroservo::sensing::SensorModel::Laboratory(_) => experiment::NOISY_START_HALF_WIDTH,
    });
    let strokes: Vec<f64> = (0..axes).map(|i| base.plant.actuator(i).cylinder.stroke).collect();
    let (segment_s, exp) = match request.segment_s {
        Some(s) if s > 0.0 && s.is_finite() => {
            (s, Experiment::new(logs, intervals(s, &base), weights, axes, half_width))
        }
        Some(s) => return Err(input(format!("--segment {s}: a segment length must be > 0 s"))),
        None => choose_segments(logs, &base, weights, &strokes, half_width)?,
    };
    let exp = exp.with_free_starts(request.free_starts.unwrap_or(half_width > 0));
    let p = keys.len();
    let initial_values: Vec<f64> = keys.iter().map(|k| k.initial).collect();
    let evaluate = |theta: &[f64]| -> Result<Vec<f64>, String> {
        let values: Vec<f64> = keys.iter().zip(theta).map(|(k, t)| k.value(*t)).collect();
        let s = model.scenario(&keys, &values).map_err(|e| e.to_string())?;
        let sim = exp.simulate(&s, &theta[p..]).map_err(|e| e.to_string())?;
        Ok(exp.residuals(&sim))
    };
    let starts = exp.start_parameters();
    let mut lo: Vec<f64> = keys.iter().map(|k| k.theta_bounds().0).collect();
    let mut hi: Vec<f64> = keys.iter().map(|k| k.theta_bounds().1).collect();
    lo.extend(std::iter::repeat_n(-MAX_START_CORRECTION, starts));
    hi.extend(std::iter::repeat_n(MAX_START_CORRECTION, starts));
    let mut options = lm::Options::default();
    if let Some(m) = request.max_iterations {
        options.max_iterations = m;
    }
    progress.start(options.max_iterations as u64, "iterations");
    let fit = lm::minimise(evaluate, &vec![0.0; p + starts], &lo, &hi, &options, |k, s| {
        progress.message(&format!("iteration {k}: weighted sum of squares {s:.6e}"));
        if k > 0 {
            progress.advance();
        }
    });
    progress.finish();
    let fit = fit.map_err(|e| Error::Run(anyhow!("the replay with the initial guesses failed: {e}")))?;
    let estimates: Vec<f64> = keys.iter().zip(&fit.theta).map(|(k, t)| k.value(*t)).collect();
    let run_model = |values: &[f64], starts: &[f64]| -> Result<(Scenario, Vec<Vec<AxisSeries>>), Error> {
        let s = model.scenario(&keys, values)?;
        let sim = exp.simulate(&s, starts).map_err(|e| Error::Run(anyhow!("replay: {e}")))?;
        Ok((s, sim))
    };
    let (_, initial) = run_model(&initial_values, &[])?;
    let (fitted_scenario, fitted) = run_model(&estimates, &fit.theta[p..])?;
    let names: Vec<String> = keys.iter().map(|k| k.key.clone()).collect();
    let all_names: Vec<String> = names.iter().cloned().chain(exp.start_names()).collect();
    let u = stats::uncertainty(&all_names, &fit.jacobian, &fit.residuals, exp.offsets()).of_first(p);
    let parameters = parameters(&keys, &fit.theta, &u);
    let mut findings = u.findings.clone();
    for (i, p) in parameters.iter().enumerate().filter(|(_, p)| p.at_bound) {
        let (bound, side) = if p.estimate <= p.initial { (p.low, "lower") } else { (p.high, "upper") };
        findings.push(stats::Finding {
            key: p.key.clone(),
            index: i,
            reason: format!(
                "ended at its {side} bound {bound} {}: the log asks for a value beyond it (on the log scale no key reaches 0, so an effect the rig does not have, a Coulomb friction or a leakage of 0, ends on its lower bound)",
                p.unit
            ),
        });
    }
    let signals = signal_rms(&exp, &exp.rms(&initial), &exp.rms(&fitted));
    let validation = match &request.validate {
        None => None,
        Some(path) => {
            let held = log::read_log(path, axes, base.config.sample_rate)?;
            let vexp = Experiment::new(vec![held], intervals(segment_s, &base), weights, axes, half_width);
            let s0 = model.scenario(&keys, &initial_values)?;
            let sim0 = vexp.simulate(&s0, &[]).map_err(|e| Error::Run(anyhow!("validation replay: {e}")))?;
            let sim1 =
                vexp.simulate(&fitted_scenario, &[]).map_err(|e| Error::Run(anyhow!("validation replay: {e}")))?;
            Some(Validation {
                log: path.display().to_string(),
                signals: signal_rms(&vexp, &vexp.rms(&sim0), &vexp.rms(&sim1)),
            })
        }
    };
    let fitted_toml = model.fitted_text(&keys, &estimates)?;
    let result = Identification {
        base: request.base.display().to_string(),
        logs: exp.logs.iter().map(|l| l.name.clone()).collect(),
        parameters,
        correlation: output::Correlation { keys: names, matrix: u.correlation.clone() },
        signals,
        segment_s,
        segments: exp.segments.len(),
        free_starts: exp.free_starts,
        residuals: fit.residuals.len(),
        residual_variance: u.residual_variance,
        position_sigma: weights.position,
        pressure_sigma: weights.pressure,
        iterations: fit.iterations,
        evaluations: fit.evaluations,
        converged: fit.converged,
        wall_time_s: started.elapsed().as_secs_f64(),
        not_identifiable: findings,
        validation,
        warnings,
    };
    Ok(Outcome { result, fitted_toml, experiment: exp, initial, fitted })
}

/// Sample intervals in `seconds` at the scenario's rate, at least one.
fn intervals(seconds: f64, s: &Scenario) -> usize {
    ((seconds * s.config.sample_rate).round() as usize).max(1)
}

/// The longest segments of the ladder whose replay with the initial
/// guesses drifts less than the allowed share of each stroke.
fn choose_segments(
    logs: Vec<log::Log>,
    base: &Scenario,
    weights: Weights,
    strokes: &[f64],
    half_width: usize,
) -> Result<(f64, Experiment), Error> {
    let axes = strokes.len();
    let longest = logs.iter().map(|l| l.rows()).max().unwrap_or(0) as f64 / base.config.sample_rate;
    let ladder: Vec<f64> = SEGMENT_LADDER_S
        .iter()
        .copied()
        .filter(|&s| s <= longest.max(SEGMENT_LADDER_S[SEGMENT_LADDER_S.len() - 1]))
        .collect();
    let mut last = None;
    for &s in &ladder {
        let exp = Experiment::new(logs.clone(), intervals(s, base), weights, axes, half_width);
        let sim =
            exp.simulate(base, &[]).map_err(|e| Error::Run(anyhow!("the replay with the initial guesses: {e}")))?;
        let drift = exp.max_drift(&sim);
        if drift.iter().zip(strokes).all(|(d, s)| *d <= ALLOWED_DRIFT_FRACTION * s) {
            return Ok((s, exp));
        }
        last = Some((s, exp));
    }
    last.ok_or_else(|| Error::Input(anyhow!("the logs are too short to cut into segments")))
}

fn parameters(keys: &[FitKey], theta: &[f64], u: &stats::Uncertainty) -> Vec<Parameter> {
    keys.iter()
        .enumerate()
        .map(|(i, k)| {
            let estimate = k.value(theta[i]);
            let sd = u.log_std[i];
            let (lo, hi) = k.theta_bounds();
            let at_bound = theta[i] <= lo + 1e-9 || theta[i] >= hi - 1e-9;
            Parameter {
                key: k.key.clone(),
                unit: k.unit.clone(),
                initial: k.initial,
                estimate,
                std_error: estimate * sd,
                ci95_low: estimate * (-stats::Z95 * sd).exp(),
                ci95_high: estimate * (stats::Z95 * sd).exp(),
                low: k.low,
                high: k.high,
                at_bound,
                identified: !at_bound && !u.findings.iter().any(|f| f.key == k.key),
            }
        })
        .collect()
}

fn signal_rms(exp: &Experiment, before: &[f64], after: &[f64]) -> Vec<SignalRms> {
    exp.signal_names()
        .into_iter()
        .zip(before.iter().zip(after))
        .map(|(signal, (b, a))| {
            let unit = if signal.starts_with('x') { "m" } else { "Pa" };
            SignalRms { signal, unit: unit.into(), rms_initial: *b, rms_fitted: *a }
        })
        .collect()
}
