//! One sample: draw, build its scenario through the scenario module (so
//! every range check applies), run it, keep its metrics and, if asked, its
//! files.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use hydroservo::error::SimError;

use super::draw::draw;
use super::plan::{Plan, Stat};
use crate::csv::csv_bytes;
use crate::run::{self, Metrics, RunError, run_into};
use crate::scenario::{self, Scenario, to_toml};
use crate::staging::Staged;

/// How a sample ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Ran to the end.
    Ok,
    /// The run stopped: the time and the variable, in words.
    Diverged(String),
    /// A drawn value outside its physical range: the message.
    Invalid(String),
}

impl Status {
    /// The `status` column.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Diverged(_) => "diverged",
            Status::Invalid(_) => "invalid",
        }
    }

    /// The `detail` column.
    pub fn detail(&self) -> &str {
        match self {
            Status::Ok => "",
            Status::Diverged(d) | Status::Invalid(d) => d,
        }
    }

    /// Parses the two columns back.
    pub fn parse(name: &str, detail: &str) -> Option<Status> {
        match name {
            "ok" => Some(Status::Ok),
            "diverged" => Some(Status::Diverged(detail.to_string())),
            "invalid" => Some(Status::Invalid(detail.to_string())),
            _ => None,
        }
    }

    /// Whether the sample failed: diverged or invalid.
    pub fn failed(&self) -> bool {
        *self != Status::Ok
    }
}

/// Which samples keep their files under `samples/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keep {
    /// Only the rows of `samples.csv`.
    None,
    /// Diverged and invalid samples, and those that ran but broke a limit.
    Failed,
    /// Every sample.
    All,
}

impl Keep {
    /// The names, in the order of the variants.
    pub const NAMES: [&'static str; 3] = ["none", "failed", "all"];

    /// `none`, `failed` or `all`.
    pub fn parse(name: &str) -> Option<Keep> {
        match name {
            "none" => Some(Keep::None),
            "failed" => Some(Keep::Failed),
            "all" => Some(Keep::All),
            _ => None,
        }
    }
}

/// One row of `samples.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The sample's index `i` in the whole sweep, from 0.
    pub sample: u64,
    /// How it ended: the `status` and `detail` columns.
    pub status: Status,
    /// One per varied key.
    pub values: Vec<f64>,
    /// One per metric column; NaN where there is none.
    pub metrics: Vec<f64>,
    /// Per axis, in the plant's order, the share of the run with the valve
    /// saturated and the time at the cavitation floor \[s\]
    /// (`valve_saturated_fraction` and `cavitation_s` of `metrics.json`):
    /// two values per axis; NaN where the sample did not run to the end.
    pub warnings: Vec<f64>,
}

impl Row {
    /// Whether the run stopped on a diverged state (the `diverged` column).
    pub fn diverged(&self) -> bool {
        matches!(self.status, Status::Diverged(_))
    }

    /// Axis `i`'s share of the run with the valve saturated; NaN if it did not run.
    pub fn saturated(&self, i: usize) -> f64 {
        self.warnings.get(2 * i).copied().unwrap_or(f64::NAN)
    }

    /// Axis `i`'s time at the cavitation floor \[s\]; NaN if it did not run.
    pub fn cavitation_s(&self, i: usize) -> f64 {
        self.warnings.get(2 * i + 1).copied().unwrap_or(f64::NAN)
    }
}

/// The directory of a kept sample in the sweep directory `out`.
pub fn sample_dir(out: &Path, i: u64) -> PathBuf {
    out.join("samples").join(sample_name(i))
}

/// The name of sample `i`'s directory under `samples/`.
fn sample_name(i: u64) -> String {
    format!("{i:06}")
}

/// The warning columns of a run's `metrics.json`: per axis its share with
/// the valve saturated and its time at the cavitation floor.
fn warning_values(run: &Metrics) -> Vec<f64> {
    run.axes.iter().flat_map(|a| [a.valve_saturated_fraction, a.cavitation_s]).collect()
}

/// The metric columns from a run's `metrics.json`.
fn metric_values(plan: &Plan, run: &Metrics) -> Vec<f64> {
    plan.metrics
        .iter()
        .map(|m| {
            let stats = run.windows.iter().find(|w| w.name == m.window)?.axes.iter().find(|a| a.axis == m.axis)?;
            match m.stat {
                Stat::RmsMm => stats.rms_mm,
                Stat::MaxAbsMm => stats.max_abs_mm,
            }
        })
        .map(|v| v.unwrap_or(f64::NAN))
        .collect()
}

/// The metric columns of a run of `s`, without its trajectory: the same
/// running metrics as `metrics.json`'s, with no rows kept.
pub fn run_metrics(plan: &Plan, s: &Scenario) -> Result<Vec<f64>, RunError> {
    run::run_metrics(s).map(|m| metric_values(plan, &m))
}

/// The metric and warning columns of a run's metrics.
fn row_values(plan: &Plan, m: &Metrics) -> (Vec<f64>, Vec<f64>) {
    (metric_values(plan, m), warning_values(m))
}

/// Runs sample `i`; errors are only those of writing kept files, which go
/// under `samples` (the staged `samples/` directory of the sweep).
pub fn run_sample(plan: &Plan, i: u64, keep: Keep, samples: &Path) -> Result<Row> {
    let d = draw(&plan.spec, i);
    let nan = || vec![f64::NAN; plan.metrics.len()];
    let no_warnings = || vec![f64::NAN; 2 * plan.axes.len()];
    let text = match plan.sample_text(&d) {
        Ok(t) => t,
        Err(e) => {
            let status = Status::Invalid(e);
            return Ok(Row { sample: i, status, values: d.values, metrics: nan(), warnings: no_warnings() });
        }
    };
    let origin = format!("sample {i}");
    let s = match scenario::from_text(&text, &origin, &plan.base_name, &plan.base_dir) {
        Ok(s) => s,
        Err(e) => {
            let status = Status::Invalid(e.to_string());
            if keep != Keep::None {
                keep_failed(samples, i, &text, &status, None)?;
            }
            return Ok(Row { sample: i, status, values: d.values, metrics: nan(), warnings: no_warnings() });
        }
    };
    let result = if keep == Keep::All {
        let dir = samples.join(sample_name(i));
        fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        run_into(&dir, &s).map(|(m, _)| row_values(plan, &m))
    } else {
        run::run_metrics(&s).map(|m| row_values(plan, &m))
    };
    // Only the simulation's failures make a failed sample; a write that
    // failed or an interruption stops the sweep.
    let result = match result {
        Ok(metrics) => Ok(metrics),
        Err(RunError::Sim(e)) => Err(e),
        Err(other) => return Err(other.into()),
    };
    let (status, metrics, warnings) = match result {
        Ok((metrics, warnings)) => {
            let broken = plan.broken_limits(&metrics);
            if keep == Keep::Failed && !broken.is_empty() {
                keep_limit_breaker(samples, i, &s, &broken)?;
            }
            (Status::Ok, metrics, warnings)
        }
        Err(e) => {
            let status = match &e {
                SimError::InvalidParameter { .. } => Status::Invalid(format!("{origin}: {e}")),
                _ => Status::Diverged(e.to_string()),
            };
            if keep != Keep::None {
                keep_failed(samples, i, &to_toml(&s.resolved), &status, stop_time(&e).map(|t| (&s, t)))?;
            }
            (status, nan(), no_warnings())
        }
    };
    Ok(Row { sample: i, status, values: d.values, metrics, warnings })
}

/// A sample that ran but broke a limit, kept by `--keep-trajectories
/// failed`: `run`'s three files (the same run again: its draws and noise
/// are functions of the sample) and `status.txt` naming what it broke.
fn keep_limit_breaker(samples: &Path, i: u64, s: &Scenario, broken: &[String]) -> Result<()> {
    let dir = samples.join(sample_name(i));
    fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    run_into(&dir, s).map_err(anyhow::Error::from)?;
    let mut staged = Staged::default();
    staged.write(&dir.join("status.txt"), format!("ok: {}\n", broken.join("; ")).as_bytes())?;
    staged.commit()
}

fn stop_time(e: &SimError) -> Option<f64> {
    match e {
        SimError::NonFinite { t_s, .. } | SimError::ControlNonFinite { t_s, .. } | SimError::Integrator { t_s, .. } => {
            Some(*t_s)
        }
        SimError::InvalidParameter { .. } => None,
    }
}

/// A failed sample's files: its scenario (which `hydroservo run` accepts
/// and which fails the same way), `status.txt`, and for a run that
/// stopped, the trajectory up to the last sample before the stop (the
/// same run cut short: the noise and the states are the same up to there).
fn keep_failed(
    samples: &Path,
    i: u64,
    scenario_text: &str,
    status: &Status,
    stopped: Option<(&Scenario, f64)>,
) -> Result<()> {
    let dir = samples.join(sample_name(i));
    fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut staged = Staged::default();
    staged.write(&dir.join("scenario.toml"), scenario_text.as_bytes())?;
    staged.write(&dir.join("status.txt"), format!("{}: {}\n", status.name(), status.detail()).as_bytes())?;
    if let Some((s, t_stop)) = stopped {
        let dt = 1.0 / s.config.sample_rate;
        let duration = ((t_stop / dt).round() - 1.0) * dt;
        if duration >= dt {
            let mut cut = s.clone();
            cut.config.duration = duration;
            for (_, w) in &mut cut.windows {
                w.start = w.start.min(duration);
                w.end = w.end.min(duration);
            }
            if let Ok(r) = run::run(&cut) {
                staged.write(&dir.join("trajectory.csv"), &csv_bytes(&r.table)?)?;
            }
        }
    }
    staged.commit()
}
