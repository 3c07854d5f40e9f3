//! The `.fmu` archive: `modelDescription.xml`, the FMU library (this
//! crate's cdylib) as `binaries/linux64/<modelIdentifier>.so`, and
//! `resources/` (the resolved scenario, the part, the GUID). Written under
//! a temporary name and renamed into place: all or none.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::{Context, Result, anyhow};
use zip::write::SimpleFileOptions;

use hydroservo_study::fmu::{Model, Part};
use hydroservo_study::scenario::{Scenario, to_toml};
use hydroservo_study::staging::Staged;

use crate::description::{FmiVersion, Header, guid, model_description};
use crate::resources::{GUID_FILE, PART_FILE, SCENARIO_FILE};

/// The file `cargo build --release -p hydroservo-fmu` makes.
pub const LIBRARY_FILE: &str = "libhydroservo_fmu.so";

/// The environment variable that names the FMU library, overriding the
/// search beside the executable.
pub const LIBRARY_ENV: &str = "HYDROSERVO_FMU_LIBRARY";

/// The FMU library: `$HYDROSERVO_FMU_LIBRARY` if set, else
/// `libhydroservo_fmu.so` in `beside` (the running executable's
/// directory: `cargo build --release` puts both in `target/release`), else
/// in `beside/deps`, where cargo leaves it when it builds the library only
/// as the command line's dependency (`cargo build --release -p
/// hydroservo-cli`); the newer of the two if both are there. The error names what was looked for and the command
/// that builds it.
pub fn find_library(beside: Option<&Path>) -> Result<PathBuf> {
    if let Some(path) = std::env::var_os(LIBRARY_ENV) {
        let path = PathBuf::from(path);
        return if path.is_file() {
            Ok(path)
        } else {
            Err(anyhow!("{LIBRARY_ENV} = {}: no such file (it names the FMU library, {LIBRARY_FILE})", path.display()))
        };
    }
    let candidates = beside.map(|d| [d.join(LIBRARY_FILE), d.join("deps").join(LIBRARY_FILE)]);
    // The newer of the two, when both are there: the other is left from an
    // earlier build.
    let newest = candidates
        .iter()
        .flatten()
        .filter_map(|p| Some((std::fs::metadata(p).ok().filter(|m| m.is_file())?.modified().ok()?, p)))
        .max_by_key(|(modified, _)| *modified);
    if let Some((_, found)) = newest {
        return Ok(found.clone());
    }
    Err(anyhow!(
        "the FMU library {LIBRARY_FILE} is not {}: build it with `cargo build --release -p hydroservo-fmu` \
         (it lands beside target/release/hydroservo), or set {LIBRARY_ENV} to its path",
        beside.map_or("found".to_string(), |d| format!("in {} nor in {}", d.display(), d.join("deps").display()))
    ))
}

/// The FMU's `modelIdentifier`: the scenario's name and the part as a C
/// identifier (`fig7_aflsc_lab_closed_loop`).
pub fn model_identifier(s: &Scenario, part: Part) -> String {
    let raw = format!("{}_{}", s.name, part.name());
    let mut id: String = raw.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    if !id.starts_with(|c: char| c.is_ascii_alphabetic()) {
        id.insert_str(0, "hydroservo_");
    }
    id
}

/// `generationDateAndTime`: `$SOURCE_DATE_EPOCH` (for a reproducible
/// archive) or now, in UTC.
fn generation_date() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
        .unwrap_or_else(|| SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs()));
    utc(secs)
}

/// `secs` after 1970-01-01T00:00:00Z as `YYYY-MM-DDThh:mm:ssZ`.
fn utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// Why an export failed.
#[derive(Debug)]
pub enum ExportError {
    /// The scenario cannot be this part (an open-loop scenario for the
    /// controller), or cannot start.
    Input(String),
    /// The library could not be read or the archive written.
    Write(anyhow::Error),
}

impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExportError::Input(e) => f.write_str(e),
            ExportError::Write(e) => write!(f, "{e:#}"),
        }
    }
}

impl std::error::Error for ExportError {}

/// Writes the FMU of `part` of `s` for `version` to `out`, with the
/// library at `library`; all or none.
pub fn export(s: &Scenario, part: Part, version: FmiVersion, library: &Path, out: &Path) -> Result<(), ExportError> {
    let model = Model::new(s.clone(), part, Path::new(".")).map_err(ExportError::Input)?;
    write(s, &model, version, library, out).map_err(ExportError::Write)
}

fn write(s: &Scenario, model: &Model, version: FmiVersion, library: &Path, out: &Path) -> Result<()> {
    let part = model.part();
    let binary =
        std::fs::read(library).with_context(|| format!("cannot read the FMU library {}", library.display()))?;
    let mut resolved = s.resolved.clone();
    let mut signals = Vec::new();
    bundle_files(&mut resolved, &mut signals)?;
    let scenario = to_toml(&resolved);
    let identifier = model_identifier(s, part);
    let tool = format!("hydroservo {}", env!("CARGO_PKG_VERSION"));
    let content = Header { model_identifier: &identifier, tool: &tool, date: "" };
    let placeholder = model_description(model, version, &content, "");
    let mut hashed: Vec<&[u8]> = vec![placeholder.as_bytes(), scenario.as_bytes(), part.name().as_bytes(), &binary];
    hashed.extend(signals.iter().map(|(_, bytes)| bytes.as_slice()));
    let guid = guid(&hashed);
    let date = generation_date();
    let description = model_description(model, version, &Header { date: &date, ..content }, &guid);
    let mut files: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), description.into_bytes()),
        (format!("binaries/{}/{identifier}.so", platform(version)), binary),
        (format!("resources/{SCENARIO_FILE}"), scenario.into_bytes()),
        (format!("resources/{PART_FILE}"), format!("{}\n", part.name()).into_bytes()),
        (format!("resources/{GUID_FILE}"), format!("{guid}\n").into_bytes()),
    ];
    files.extend(signals.into_iter().map(|(name, bytes)| (format!("resources/{name}"), bytes)));
    let zipped = archive(&files)?;
    let mut staged = Staged::default();
    staged.write(out, &zipped)?;
    staged.commit()
}

/// The CSV signals the scenario reads (`file` of an open-loop command, named
/// absolutely in the resolved scenario), into `signals` as
/// `signals/<n>-<name>` and named so in `resolved`, relative to the
/// resources directory an instance resolves the scenario from.
fn bundle_files(resolved: &mut toml::Table, signals: &mut Vec<(String, Vec<u8>)>) -> Result<()> {
    for (key, value) in resolved.iter_mut() {
        match value {
            toml::Value::Table(inner) => bundle_files(inner, signals)?,
            toml::Value::String(path) if key == "file" => {
                let bytes = std::fs::read(&*path).with_context(|| format!("cannot read the signal file {path}"))?;
                let stem = Path::new(&*path).file_name().and_then(|n| n.to_str()).unwrap_or("signal.csv");
                let name = format!("signals/{}-{stem}", signals.len() + 1);
                *path = name.clone();
                signals.push((name, bytes));
            }
            _ => {}
        }
    }
    Ok(())
}

/// The binaries' directory: FMI 2's platform name, FMI 3's platform tuple.
fn platform(version: FmiVersion) -> &'static str {
    match version {
        FmiVersion::Two => "linux64",
        FmiVersion::Three => "x86_64-linux",
    }
}

fn archive(files: &[(String, Vec<u8>)]) -> Result<Vec<u8>> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in files {
        zip.start_file(name.as_str(), options).with_context(|| format!("cannot add {name} to the FMU"))?;
        zip.write_all(bytes).with_context(|| format!("cannot add {name} to the FMU"))?;
    }
    Ok(zip.finish().context("cannot finish the FMU archive")?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Beside the executable, else in deps/, the newer of the two; the
    /// error names both places and the build command.
    #[test]
    fn the_library_is_found_beside_the_executable_or_in_deps() {
        if std::env::var_os(LIBRARY_ENV).is_some() {
            return; // the variable decides, as it should
        }
        let dir = tempfile::tempdir().unwrap();
        let e = find_library(Some(dir.path())).unwrap_err().to_string();
        assert!(e.contains("cargo build --release -p hydroservo-fmu") && e.contains("deps"), "{e}");
        std::fs::create_dir(dir.path().join("deps")).unwrap();
        let in_deps = dir.path().join("deps").join(LIBRARY_FILE);
        std::fs::write(&in_deps, b"x").unwrap();
        assert_eq!(find_library(Some(dir.path())).unwrap(), in_deps);
        let beside = dir.path().join(LIBRARY_FILE);
        std::fs::write(&beside, b"x").unwrap();
        let later = std::time::SystemTime::now() + std::time::Duration::from_secs(60);
        std::fs::File::options().write(true).open(&beside).unwrap().set_modified(later).unwrap();
        assert_eq!(find_library(Some(dir.path())).unwrap(), beside);
    }

    #[test]
    fn identifiers_and_dates() {
        let s = hydroservo_study::scenario::load_preset("fig7-aflsc-lab").unwrap();
        assert_eq!(model_identifier(&s, Part::ClosedLoop), "fig7_aflsc_lab_closed_loop");
        assert_eq!(utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc(951_782_400 + 3661), "2000-02-29T01:01:01Z");
        assert_eq!(utc(1_798_761_599), "2026-12-31T23:59:59Z");
    }
}
