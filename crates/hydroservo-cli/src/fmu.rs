//! `hydroservo fmu`: a scenario's part as an FMI co-simulation FMU. The
//! FMU's binary is the `hydroservo-fmu` library, found beside this
//! executable or through `$HYDROSERVO_FMU_LIBRARY`.

use std::path::{Path, PathBuf};

use anyhow::anyhow;

use hydroservo_fmu::{ExportError, FmiVersion, export as write_fmu, find_library};
use hydroservo_study::Error;
use hydroservo_study::fmu::Part;
use hydroservo_study::scenario;

/// Writes the FMU of `part` of the scenario (a file or a preset) for FMI
/// `fmi` to `out`.
pub fn export(
    file: Option<PathBuf>,
    preset: Option<String>,
    out: &Path,
    fmi: &str,
    part: &str,
    quiet: bool,
) -> Result<(), Error> {
    let version = FmiVersion::parse(fmi).map_err(|e| Error::Input(anyhow!("--{e}")))?;
    let part = Part::parse(part).map_err(|e| Error::Input(anyhow!("--{e}")))?;
    if out.extension().and_then(|e| e.to_str()) != Some("fmu") {
        return Err(Error::Input(anyhow!(
            "--out = {:?}: allowed is a file name ending in .fmu",
            out.display().to_string()
        )));
    }
    let scenario = scenario::load(file.as_deref(), preset.as_deref())?;
    let exe = std::env::current_exe().ok();
    let library = find_library(exe.as_deref().and_then(Path::parent)).map_err(Error::Input)?;
    write_fmu(&scenario, part, version, &library, out).map_err(|e| match e {
        ExportError::Input(e) => Error::Input(anyhow!("scenario {}: {e}", scenario.name)),
        ExportError::Write(e) => Error::Run(e),
    })?;
    if !quiet {
        let size = std::fs::metadata(out).map_or(0, |m| m.len());
        println!(
            "wrote {} ({} part of {}, FMI {}, {:.1} MB)",
            out.display(),
            part,
            scenario.name,
            if version == FmiVersion::Two { "2.0" } else { "3.0" },
            size as f64 / 1e6
        );
    }
    Ok(())
}
