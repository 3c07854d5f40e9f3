//! `hydroservo.export_fmu`: a scenario's part as an FMI co-simulation FMU,
//! as `hydroservo fmu` writes it. The FMU's binary is the
//! `hydroservo-fmu` library: `library=`, else `$HYDROSERVO_FMU_LIBRARY`.

use std::path::PathBuf;

use hydroservo_fmu::{ExportError, FmiVersion, LIBRARY_ENV, export, find_library};
use hydroservo_study::fmu::Part;
use pyo3::prelude::*;

use crate::Source;
use crate::call::detached;
use crate::error::Error;

/// Writes the FMU of `part` (`"closed-loop"`, `"plant"` or `"controller"`)
/// of a scenario (a dict, a path or TOML text, or `preset=NAME`) for FMI
/// `fmi` (2 or 3) to `out` (a `.fmu` file), all or none; returns `out`.
/// `library` is the FMU library `libhydroservo_fmu.so` (`cargo build
/// --release -p hydroservo-fmu`), by default `$HYDROSERVO_FMU_LIBRARY`.
#[pyfunction]
#[pyo3(signature = (out, scenario=None, *, preset=None, part="closed-loop", fmi=2, library=None))]
pub fn export_fmu(
    py: Python<'_>,
    out: PathBuf,
    scenario: Option<&Bound<'_, PyAny>>,
    preset: Option<String>,
    part: &str,
    fmi: u32,
    library: Option<PathBuf>,
) -> PyResult<PathBuf> {
    let source = Source::from_python("scenario", scenario, preset).map_err(|e| e.into_py(py))?;
    let version = FmiVersion::parse(&fmi.to_string()).map_err(|e| Error::Message(e).into_py(py))?;
    let part = Part::parse(part).map_err(|e| Error::Message(e).into_py(py))?;
    if out.extension().and_then(|e| e.to_str()) != Some("fmu") {
        let message = format!("out = {:?}: allowed is a file name ending in .fmu", out.display().to_string());
        return Err(Error::Message(message).into_py(py));
    }
    detached(py, move || {
        let s = source.scenario()?;
        let library = match library {
            Some(path) if path.is_file() => path,
            Some(path) => {
                return Err(Error::Message(format!("library = {:?}: no such file", path.display().to_string())));
            }
            None => {
                find_library(None).map_err(|e| Error::Message(format!("{e:#} (or pass library=; {LIBRARY_ENV})")))?
            }
        };
        export(&s, part, version, &library, &out).map_err(|e| match e {
            ExportError::Input(e) => Error::Message(format!("scenario {}: {e}", s.name)),
            ExportError::Write(e) => Error::Failed(format!("{e:#}")),
        })?;
        Ok(out)
    })
}
