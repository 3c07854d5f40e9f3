//! A run's three files: `trajectory.csv`, `metrics.json` and the resolved
//! `scenario.toml`, staged and moved into place together.

use std::path::Path;
use std::time::Duration;

use anyhow::{Context, Result};

use super::error::RunError;
use super::metrics::Metrics;
use super::runner::{RunOutput, run_to_csv};
use crate::csv::csv_bytes;
use crate::scenario::{Scenario, to_toml};
use crate::staging::Staged;

/// Stages the three files of a finished run (renamed into place on commit).
pub fn stage_run(staged: &mut Staged, dir: &Path, scenario: &Scenario, result: &RunOutput) -> Result<()> {
    staged.write(&dir.join("trajectory.csv"), &csv_bytes(&result.table)?)?;
    stage_metrics(staged, dir, scenario, &result.metrics)
}

/// Stages `metrics.json` and `scenario.toml`.
fn stage_metrics(staged: &mut Staged, dir: &Path, scenario: &Scenario, metrics: &Metrics) -> Result<()> {
    let json = serde_json::to_string_pretty(metrics).context("serialising metrics")?;
    staged.write(&dir.join("metrics.json"), format!("{json}\n").as_bytes())?;
    staged.write(&dir.join("scenario.toml"), to_toml(&scenario.resolved).as_bytes())?;
    Ok(())
}

/// Writes `trajectory.csv`, `metrics.json` and `scenario.toml` of a finished run into `dir`.
pub fn write_run(dir: &Path, scenario: &Scenario, result: &RunOutput) -> Result<()> {
    let mut staged = Staged::default();
    stage_run(&mut staged, dir, scenario, result)?;
    staged.commit()
}

/// Runs `scenario` into `dir`: `trajectory.csv` is streamed as the samples
/// are simulated, then `metrics.json` and `scenario.toml` are written and
/// the three move into place together. Memory does not grow with the
/// duration.
pub fn run_into(dir: &Path, scenario: &Scenario) -> Result<(Metrics, Duration), RunError> {
    let mut staged = Staged::default();
    let path = dir.join("trajectory.csv");
    let mut file = staged.create(&path).map_err(RunError::Write)?;
    let (metrics, elapsed) = run_to_csv(scenario, &mut file, &path.display().to_string())?;
    drop(file);
    stage_metrics(&mut staged, dir, scenario, &metrics).map_err(RunError::Write)?;
    staged.commit().map_err(RunError::Write)?;
    Ok((metrics, elapsed))
}
