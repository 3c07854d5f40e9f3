//! `import hydroservo`: the command line's `run`, `list`, `show`,
//! `reproduce` and `sweep` as Python functions that return numpy arrays and
//! dicts instead of files.
//!
//! Every call goes through the functions the command line calls
//! (`hydroservo-study`'s scenario, run, analyze, paper and sweep modules,
//! `hydroservo-report`'s reproduction and sweep pages), so a scenario gives
//! the same numbers here as in `hydroservo run`. The simulation runs with the GIL released, so Python
//! threads run scenarios in parallel; a panic is caught at the boundary
//! and raised as `hydroservo.InternalError`.

mod call;
mod convert;
mod error;
mod fmu;
mod identify;

use std::path::{Path, PathBuf};

use hydroservo_report::reproduce as report_reproduce;
use hydroservo_report::sweep::Pages;
use hydroservo_study::analyze::{self as study_analyze, Points};
use hydroservo_study::paper::ClaimsFile;
use hydroservo_study::paper::runs::{claim_scenarios, evaluate_all, run_all};
use hydroservo_study::presets as study_presets;
use hydroservo_study::progress::Silent;
use hydroservo_study::run::{self as study_run, RunOutput};
use hydroservo_study::scenario::{self, InputError, to_toml};
use hydroservo_study::sweep::results::{self, Meta, Shard};
use hydroservo_study::sweep::sample::{Keep, Row};
use hydroservo_study::sweep::{self as study_sweep};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use call::detached;
use error::{Error, guarded_py};

/// Most operating points `analyze` takes, as the command line's `--positions`.
const MAX_POSITIONS: usize = 1000;
/// Most worker threads, as the command line's `--jobs`.
const MAX_JOBS: usize = 1024;

/// `jobs`, when given, in `[1, MAX_JOBS]`: each is a thread.
fn check_jobs(jobs: Option<usize>) -> Result<(), Error> {
    match jobs {
        Some(j) if !(1..=MAX_JOBS).contains(&j) => Err(Error::Message(format!(
            "jobs = {j}: must be in [1, {MAX_JOBS}] (as the command line's --jobs), or None for one per core"
        ))),
        _ => Ok(()),
    }
}

/// Where a scenario (or a sweep) comes from.
enum Source {
    /// Text with its origin for messages (a dict becomes text).
    Text { text: String, origin: String },
    /// A file.
    File(PathBuf),
    /// A built-in one.
    Preset(String),
}

impl Source {
    /// `what` (a dict, a path or TOML text) or `preset`, exactly one.
    fn from_python(what: &str, value: Option<&Bound<'_, PyAny>>, preset: Option<String>) -> Result<Source, Error> {
        match (value, preset) {
            (None, Some(name)) => Ok(Source::Preset(name)),
            (Some(v), None) => {
                if let Ok(d) = v.cast::<PyDict>() {
                    let table = convert::toml_table(d, "").map_err(|e| Error::Message(format!("{what} dict: {e}")))?;
                    let text = toml::to_string(&table).map_err(|e| Error::Message(format!("{what} dict: {e}")))?;
                    Ok(Source::Text { text, origin: format!("{what} dict") })
                } else if let Ok(s) = v.cast::<PyString>() {
                    let s = s.to_str().map_err(|e| Error::Message(format!("{what}: {e}")))?;
                    // One line that parses as TOML (`duration = 2.0`) is TOML,
                    // not a path: no file name parses as a TOML table.
                    let one_line_toml = !s.contains('\n')
                        && !s.trim().is_empty()
                        && s.parse::<toml::Table>().is_ok_and(|t| !t.is_empty());
                    Ok(if s.contains('\n') || one_line_toml {
                        Source::Text { text: s.to_string(), origin: format!("{what} text") }
                    } else {
                        Source::File(PathBuf::from(s))
                    })
                } else if let Ok(path) = v.extract::<PathBuf>() {
                    Ok(Source::File(path))
                } else {
                    Err(Error::Type(format!("{what}: expected a dict, a path or TOML text, not {}", v.get_type())))
                }
            }
            (None, None) => Err(Error::Message(format!("give a {what} (a dict, a path or TOML text) or preset=NAME"))),
            (Some(_), Some(_)) => Err(Error::Message(format!("give a {what} or preset=NAME, not both"))),
        }
    }

    /// The validated scenario. Text has the name `scenario` unless it gives
    /// one; its relative paths start at the working directory.
    fn scenario(&self) -> Result<scenario::Scenario, Error> {
        Ok(match self {
            Source::Text { text, origin } => scenario::from_text(text, origin, "scenario", Path::new("."))?,
            Source::File(path) => scenario::load_file(path)?,
            Source::Preset(name) => scenario::load_preset(name)?,
        })
    }
}

/// The result of [`run`]: the command line's three files as Python values.
#[pyclass(module = "hydroservo", name = "RunResult", frozen)]
struct RunResult {
    /// The scenario's name.
    #[pyo3(get)]
    name: String,
    /// `trajectory.csv`: column name → 1-D float64 array, in the CSV's order.
    #[pyo3(get)]
    trajectory: Py<PyDict>,
    /// `metrics.json` as dicts and lists.
    #[pyo3(get)]
    metrics: Py<PyAny>,
    /// `scenario.toml`: the scenario with every default written out, which
    /// `run` accepts as is.
    #[pyo3(get)]
    scenario: String,
    /// Time the simulation took [s] (what `hydroservo run` prints as
    /// "simulated in").
    #[pyo3(get)]
    elapsed: f64,
    /// What `hydroservo run` prints on stderr, each line as it prints it
    /// (`warning: ...`, `error: ...` for a loop the checks call unstable);
    /// each was also issued as a `HydroservoWarning`.
    #[pyo3(get)]
    warnings: Vec<String>,
}

#[pymethods]
impl RunResult {
    /// The trajectory as a `pandas.DataFrame`, one column per array (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dataframe(py, self.trajectory.bind(py).as_any())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let t = self.trajectory.bind(py);
        let rows = t.values().get_item(0).ok().and_then(|a| a.len().ok()).unwrap_or(0);
        format!("<RunResult {}: {} columns x {} rows>", self.name, t.len(), rows)
    }
}

fn dataframe<'py>(py: Python<'py>, columns: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let pandas = py.import("pandas").map_err(|e| {
        pyo3::exceptions::PyImportError::new_err(format!("to_pandas() needs pandas (pip install pandas): {e}"))
    })?;
    pandas.getattr("DataFrame")?.call1((columns,))
}

/// The trajectory's columns as arrays: each column's values move into its
/// array, without a copy.
fn trajectory(py: Python<'_>, out: RunOutput) -> PyResult<Py<PyDict>> {
    let dict = PyDict::new(py);
    for c in out.table.columns {
        dict.set_item(c.name, c.values.into_pyarray(py))?;
    }
    Ok(dict.unbind())
}

fn json(value: &impl serde::Serialize) -> Result<String, Error> {
    serde_json::to_string(value).map_err(|e| Error::Failed(format!("serialising: {e}")))
}

/// Issues each line as a `HydroservoWarning`, as the command line prints it.
fn warn_all(py: Python<'_>, lines: &[String]) -> PyResult<()> {
    let category = error::class(py, "HydroservoWarning")?;
    for w in lines {
        // Level 2: the caller of the argument-checking wrapper, the user's line.
        PyErr::warn(py, &category, &std::ffi::CString::new(w.as_str()).unwrap_or_default(), 2)?;
    }
    Ok(())
}

/// Runs one scenario, as `hydroservo run FILE` or `hydroservo run --preset NAME`.
///
/// `scenario` is a dict (the keys of a scenario file, tables as nested
/// dicts, arrays of tables as lists of dicts), a `pathlib.Path` or a `str`
/// path to a scenario file, or TOML text (a `str` with a newline). Or give
/// `preset`, a name from `presets()`. Returns a `RunResult`.
///
/// Raises `ScenarioError` for bad input and `SimulationDiverged` when the
/// run stops. What the command line prints as warnings (and the loop
/// checks' errors) is issued as `HydroservoWarning` and kept in
/// `RunResult.warnings`. The simulation runs with the GIL released.
#[pyfunction]
#[pyo3(signature = (scenario=None, *, preset=None))]
fn run(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>, preset: Option<String>) -> PyResult<RunResult> {
    let source = Source::from_python("scenario", scenario, preset).map_err(|e| e.into_py(py))?;
    let (name, resolved, out, metrics, warnings) = detached(py, move || {
        let s = source.scenario()?;
        let mut warnings: Vec<String> = s.warnings.iter().map(|w| format!("warning: {w}")).collect();
        match study_analyze::loop_findings(&s) {
            Ok(findings) => warnings.extend(findings.iter().map(|f| format!("{}: {}", f.level, f.message))),
            Err(e) => warnings.push(format!("warning: the loops were not checked: {e}")),
        }
        let out = study_run::run(&s).map_err(|e| Error::run(&s.name, e))?;
        warnings.extend(study_run::warnings(&s, &out.metrics).iter().map(|w| format!("warning: {w}")));
        let metrics = json(&out.metrics)?;
        Ok((s.name.clone(), to_toml(&s.resolved), out, metrics, warnings))
    })?;
    warn_all(py, &warnings)?;
    let elapsed = out.elapsed.as_secs_f64();
    Ok(RunResult {
        name,
        trajectory: guarded_py(py, || trajectory(py, out))?,
        metrics: convert::json_to_py(py, &metrics)?.unbind(),
        scenario: resolved,
        elapsed,
        warnings,
    })
}

/// The built-in scenarios, as `hydroservo list`: name → description, in
/// the command line's order.
#[pyfunction]
fn presets(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let dict = PyDict::new(py);
    for (name, text) in study_presets::PRESETS {
        let description = scenario::description(text, name).map_err(|e| Error::Input(e).into_py(py))?;
        dict.set_item(*name, description)?;
    }
    Ok(dict)
}

/// A built-in scenario's (or sweep's) TOML text, as `hydroservo show NAME`:
/// a starting point for your own (`tomllib.loads` gives the dict `run`
/// accepts).
#[pyfunction]
fn show(py: Python<'_>, name: &str) -> PyResult<&'static str> {
    study_sweep::presets::show(name).map_err(|e| Error::Input(e).into_py(py))
}

/// Linearises the scenario's plant at rest, as `hydroservo analyze`: at mid
/// stroke and `positions` points across the stroke, or at `at` (one
/// position per cylinder, m). Returns a dict shaped like `analysis.json`:
/// the operating points with their coupled modes and per-axis frequencies
/// and margins, the FL design checks, the sine-dwell cross-check and the
/// findings, each finding also issued as a `HydroservoWarning`.
#[pyfunction]
#[pyo3(signature = (scenario=None, *, preset=None, positions=9, at=None))]
fn analyze<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    preset: Option<String>,
    positions: usize,
    at: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    let source = Source::from_python("scenario", scenario, preset).map_err(|e| e.into_py(py))?;
    if !(1..=MAX_POSITIONS).contains(&positions) {
        return Err(Error::Input(InputError::Message(format!(
            "positions = {positions}: must be in [1, {MAX_POSITIONS}] (as hydroservo analyze --positions)"
        )))
        .into_py(py));
    }
    let text = detached(py, move || {
        let s = source.scenario()?;
        let points = match at {
            Some(x) => Points::At(study_analyze::check_positions(&s, &x)?),
            None => Points::Across(positions),
        };
        let a = study_analyze::analyze(&s, &points).map_err(|e| Error::sim(&s.name, e))?;
        let findings: Vec<String> = a.findings.iter().map(|f| format!("{}: {}", f.level, f.message)).collect();
        Ok((json(&a)?, findings))
    })?;
    warn_all(py, &text.1)?;
    convert::json_to_py(py, &text.0)
}

/// Reruns the paper's scenarios and evaluates its claims, as
/// `hydroservo reproduce`. Returns the claims (the entries of
/// `claims.json`) as a list of dicts.
///
/// With `out` (a directory, created if missing) it writes everything
/// `hydroservo reproduce --out` writes: per-scenario outputs, figures,
/// `claims.json` and `report.html`. Without it, it runs the scenarios and
/// evaluates the claims only. With `check`, a claim that fails raises
/// `ClaimsFailed`. `jobs` worker threads, one per core by default.
#[pyfunction]
#[pyo3(signature = (out=None, check=false, jobs=None))]
fn reproduce<'py>(
    py: Python<'py>,
    out: Option<PathBuf>,
    check: bool,
    jobs: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    check_jobs(jobs).map_err(|e| e.into_py(py))?;
    let text = detached(py, move || match out {
        Some(dir) => {
            let opts = report_reproduce::Options { out: dir, jobs, single_file: false };
            json(&ClaimsFile { claims: report_reproduce::reproduce(&opts, &Silent)? })
        }
        None => {
            let runs = run_all(&claim_scenarios()?, jobs, &Silent, |_, run| Ok(run))?;
            json(&ClaimsFile { claims: evaluate_all(&runs).map_err(|e| Error::Failed(format!("{e:#}")))? })
        }
    })?;
    let claims = convert::json_to_py(py, &text)?.get_item("claims")?;
    if check {
        let failed = claims
            .try_iter()?
            .map(|c| c.and_then(|c| c.get_item("pass")?.is_truthy()))
            .collect::<PyResult<Vec<bool>>>()?
            .iter()
            .filter(|pass| !**pass)
            .count();
        if failed > 0 {
            let e = error::class(py, "ClaimsFailed")?.call1((format!("{failed} claim(s) failed"), &claims))?;
            return Err(PyErr::from_value(e));
        }
    }
    Ok(claims)
}

/// The result of [`sweep`]: `samples.csv`, `summary.json` and `sweep.json`
/// as Python values.
#[pyclass(module = "hydroservo", name = "SweepResult", frozen)]
struct SweepResult {
    /// The sweep's name.
    #[pyo3(get)]
    name: String,
    /// `samples.csv` by column: `sample` (int64), `status` and `detail`
    /// (lists of str), each varied key, each metric and each axis's
    /// `valve_saturated_fraction` and `cavitation_s` (float64, NaN where a
    /// sample failed), `diverged` (bool).
    #[pyo3(get)]
    samples: Py<PyDict>,
    /// `summary.json`: percentiles of every metric and the limits' pass fractions.
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// `sweep.json`: what was run.
    #[pyo3(get)]
    meta: Py<PyAny>,
    /// What the command line says on stderr of this sweep (a varied key
    /// with no effect, draws outside a key's range, none of its samples
    /// ran to the end), each also issued as a `HydroservoWarning`.
    #[pyo3(get)]
    warnings: Vec<String>,
}

#[pymethods]
impl SweepResult {
    /// The samples as a `pandas.DataFrame`, one row per sample (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        dataframe(py, self.samples.bind(py).as_any())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let n = self.samples.bind(py).get_item("sample").ok().flatten().and_then(|a| a.len().ok()).unwrap_or(0);
        format!("<SweepResult {}: {n} samples>", self.name)
    }
}

/// `samples.csv`'s columns, named by its header.
fn sample_columns<'py>(py: Python<'py>, meta: &Meta, rows: Vec<Row>) -> PyResult<Bound<'py, PyDict>> {
    let header = results::header(meta);
    let dict = PyDict::new(py);
    dict.set_item(&header[0], rows.iter().map(|r| r.sample as i64).collect::<Vec<_>>().into_pyarray(py))?;
    dict.set_item(&header[1], PyList::new(py, rows.iter().map(|r| r.status.name()))?)?;
    let values = meta.vary.len();
    let detail = 2 + values + meta.metrics.len();
    for (k, name) in header[2..detail].iter().enumerate() {
        let column: Vec<f64> =
            rows.iter().map(|r| if k < values { r.values[k] } else { r.metrics[k - values] }).collect();
        dict.set_item(name, column.into_pyarray(py))?;
    }
    dict.set_item(&header[detail], PyList::new(py, rows.iter().map(|r| r.status.detail()))?)?;
    // The warning columns after `detail`: two per axis, then `diverged`.
    let warnings = results::warning_columns(meta);
    if let Some((diverged, per_axis)) = warnings.split_last() {
        for (k, name) in per_axis.iter().enumerate() {
            let column: Vec<f64> = rows.iter().map(|r| r.warnings.get(k).copied().unwrap_or(f64::NAN)).collect();
            dict.set_item(name, column.into_pyarray(py))?;
        }
        let column: Vec<bool> = rows.iter().map(Row::diverged).collect();
        dict.set_item(diverged, column.into_pyarray(py))?;
    }
    Ok(dict)
}

fn keep(name: &str) -> Result<Keep, Error> {
    Keep::parse(name)
        .ok_or_else(|| Error::Message(format!("keep_trajectories = {name:?}: must be \"none\", \"failed\" or \"all\"")))
}

/// A Monte-Carlo or grid study of a scenario, as `hydroservo sweep`.
///
/// `sweep` is a sweep file's content as a dict, a path to a sweep file, or
/// its TOML text; or give `preset` (`"fig7-robustness"`). With `out` it
/// writes what `hydroservo sweep --out` writes (`samples.csv`,
/// `summary.json`, `sweep.json`, figures and `sweep.html`); without it,
/// nothing. `jobs` worker threads (one per core by default), `shard` "I/N"
/// for part I of N, `keep_trajectories` "none", "failed" or "all" (needs
/// `out`). Returns a `SweepResult`.
#[pyfunction]
#[pyo3(signature = (sweep=None, *, preset=None, out=None, jobs=None, shard="0/1", keep_trajectories="none"))]
#[allow(clippy::too_many_arguments)]
fn sweep(
    py: Python<'_>,
    sweep: Option<&Bound<'_, PyAny>>,
    preset: Option<String>,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    shard: &str,
    keep_trajectories: &str,
) -> PyResult<SweepResult> {
    let prepared = (|| {
        check_jobs(jobs)?;
        let shard = Shard::parse(shard).map_err(|e| Error::Message(e.replace("--shard", "shard")))?;
        let keep = keep(keep_trajectories)?;
        if keep != Keep::None && out.is_none() {
            return Err(Error::Message("keep_trajectories needs out, the directory to keep them in".into()));
        }
        let source = Source::from_python("sweep", sweep, preset)?;
        Ok((shard, keep, source))
    })();
    let (shard, keep, source) = prepared.map_err(|e| e.into_py(py))?;
    let (meta, rows, summary_json, meta_json, warnings) = detached(py, move || {
        let (file, preset, text) = match source {
            Source::Text { text, origin } => (None, None, Some((text, origin))),
            Source::File(path) => (Some(path), None, None),
            Source::Preset(name) => (None, Some(name), None),
        };
        let opts = study_sweep::Options { file, preset, text, out, jobs, shard, keep };
        let done = study_sweep::sweep(&opts, &Silent, &Pages)?;
        let warnings: Vec<String> = done
            .warnings
            .iter()
            .cloned()
            .chain(study_sweep::none_ran(&done.summary, opts.out.as_deref()))
            .map(|w| format!("warning: {w}"))
            .collect();
        let (summary_json, meta_json) = (json(&done.summary)?, json(&done.meta)?);
        Ok((done.meta, done.rows, summary_json, meta_json, warnings))
    })?;
    warn_all(py, &warnings)?;
    Ok(SweepResult {
        name: meta.name.clone(),
        samples: guarded_py(py, || sample_columns(py, &meta, rows))?.unbind(),
        summary: convert::json_to_py(py, &summary_json)?.unbind(),
        meta: convert::json_to_py(py, &meta_json)?.unbind(),
        warnings,
    })
}

/// Panics in Rust, inside the same guard as every other call: lets the
/// tests check that a panic arrives as `InternalError`.
#[pyfunction]
fn _panic(py: Python<'_>, message: String) -> PyResult<()> {
    detached(py, move || -> Result<(), Error> { panic!("{message}") })
}

/// Waits for the cleanup of interrupted calls (registered with `atexit`).
#[pyfunction]
fn _join_pending(py: Python<'_>) {
    call::join_pending(py);
}

/// The extension module `hydroservo._hydroservo`; `hydroservo` re-exports it.
#[pymodule]
fn _hydroservo(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(show, m)?)?;
    m.add_function(wrap_pyfunction!(reproduce, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(fmu::export_fmu, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    m.add_function(wrap_pyfunction!(_join_pending, m)?)?;
    // No partial file outlives the interpreter: its exit waits for the
    // cleanup of interrupted calls.
    m.py().import("atexit")?.call_method1("register", (m.getattr("_join_pending")?,))?;
    m.add_class::<RunResult>()?;
    m.add_class::<SweepResult>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // numpy's C API now, not at the first array: loading it later can be
    // cut short by a pending KeyboardInterrupt, which would panic there.
    drop(numpy::PyArray1::<f64>::zeros(m.py(), 0, false));
    Ok(())
}
