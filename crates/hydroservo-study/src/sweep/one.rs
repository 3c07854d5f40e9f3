//! One sample of a sweep run alone (`hydroservo sweep FILE --sample I`):
//! the sample's scenario, drawn as the sweep draws it (its values and its
//! noise seed are functions of the sweep's seed and `I`), run into a
//! directory as `run` writes one. Its `metrics.json` holds the numbers of
//! row `I` of the sweep's `samples.csv`, bit for bit, and its
//! `trajectory.csv` shows how they came about.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::anyhow;

use super::draw::draw;
use super::plan;
use crate::error::Error;
use crate::run::{Metrics, RunError, run_into};
use crate::scenario::{self, Scenario};
use crate::staging::prepare_out_dir;

/// Which sweep, which sample, where to.
#[derive(Debug, Clone)]
pub struct OneSample {
    /// The sweep file, or
    pub file: Option<PathBuf>,
    /// a built-in sweep.
    pub preset: Option<String>,
    /// The sample's index in the whole sweep, from 0.
    pub sample: u64,
    /// The directory its files go to.
    pub out: PathBuf,
}

/// Builds sample `opts.sample` of the sweep and runs it into `opts.out`:
/// its scenario, its metrics and how long it took. A sample whose drawn
/// values are out of range is bad input (exit 2), one that diverges a
/// failed run (exit 1); neither writes a file.
pub fn run_one(opts: &OneSample) -> Result<(Scenario, Metrics, Duration), Error> {
    let (text, origin, name, dir) = plan::load_text(opts.file.as_deref(), opts.preset.as_deref())?;
    let plan = plan::prepare(&text, &origin, &name, &dir)?;
    let total = plan.spec.total();
    let i = opts.sample;
    if i >= total {
        return Err(Error::Input(anyhow!("--sample {i}: the sweep {} has samples 0 to {}", plan.spec.name, total - 1)));
    }
    let origin = format!("sample {i} of the sweep {}", plan.spec.name);
    let text = plan.sample_text(&draw(&plan.spec, i)).map_err(|e| Error::Input(anyhow!("{origin}: {e}")))?;
    let s = scenario::from_text(&text, &origin, &plan.base_name, &plan.base_dir)
        .map_err(|e| Error::Input(anyhow!("{origin} is invalid, as its row in samples.csv says: {e}")))?;
    let _lock = prepare_out_dir(&opts.out)?;
    let (metrics, elapsed) = run_into(&opts.out, &s).map_err(|e| match e {
        RunError::Sim(e) => Error::Run(anyhow!(
            "{origin} diverged, as its row in samples.csv says: {e} (`--keep-trajectories failed` keeps its \
             trajectory up to there)"
        )),
        other => Error::Run(other.into()),
    })?;
    Ok((s, metrics, elapsed))
}
