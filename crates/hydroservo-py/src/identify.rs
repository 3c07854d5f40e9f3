//! `hydroservo.identify(...)`: `hydroservo identify` from Python. The fit
//! runs through the same study function as the command line; the result
//! is `identify.json`'s content as a dict, and with `out` the three files
//! are written there, all or none.

use std::path::PathBuf;

use hydroservo_report::identify as page;
use hydroservo_study::identify::{self as study_identify, Request};
use hydroservo_study::progress::Silent;
use hydroservo_study::staging::prepare_out_dir;
use hydroservo_study::workers;
use pyo3::prelude::*;

use crate::call::detached;
use crate::convert;
use crate::error::Error;

/// Most worker threads, as the command line's `--jobs`.
const MAX_JOBS: usize = 1024;

/// Fits the keys `fit` of the scenario file `base` to the measured logs
/// `data` (CSV files with trajectory.csv's columns), as
/// `hydroservo identify` (docs/identify.md). Each item of `fit` is `KEY`
/// or `KEY=LOW..HIGH`. With `validate`, the fitted model's prediction
/// error on that held-out log; with `out`, `identify.json`, `fitted.toml`
/// and `identify.html` there. `jobs` worker threads, `segment` the segment
/// length in seconds. Returns identify.json's content as a dict.
#[pyfunction]
#[pyo3(signature = (base, data, fit, *, out=None, jobs=None, validate=None, segment=None))]
#[allow(clippy::too_many_arguments)]
pub fn identify<'py>(
    py: Python<'py>,
    base: PathBuf,
    data: Vec<PathBuf>,
    fit: Vec<String>,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    validate: Option<PathBuf>,
    segment: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(j) = jobs.filter(|j| !(1..=MAX_JOBS).contains(j)) {
        return Err(Error::Message(format!("jobs = {j}: must be in [1, {MAX_JOBS}]")).into_py(py));
    }
    let request = Request { base, data, fit, validate, segment_s: segment, ..Request::default() };
    let text = detached(py, move || {
        let _lock = match &out {
            Some(dir) => Some(prepare_out_dir(dir)?),
            None => None,
        };
        let pool = workers::pool(jobs)?;
        let outcome = pool.install(|| study_identify::identify(&request, &Silent))?;
        if let Some(dir) = &out {
            page::write(dir, &outcome).map_err(|e| Error::Failed(format!("{e:#}")))?;
        }
        serde_json::to_string(&outcome.result).map_err(|e| Error::Failed(e.to_string()))
    })?;
    convert::json_to_py(py, &text)
}
