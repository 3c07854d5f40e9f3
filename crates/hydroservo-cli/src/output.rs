//! Writing results: CSV, JSON and TOML files, each written to a temporary
//! name and renamed into place, so that an interrupted run never leaves a
//! truncated file that looks complete.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};

use crate::failure::Failure;
use crate::run::RunOutput;
use crate::scenario::{Scenario, to_toml};
use crate::table::Table;

/// The trajectory as CSV: a header row, then one row per sample. Numbers
/// in shortest round-trip form; `NaN`, `inf`, `-inf` for the others.
pub fn csv_bytes(table: &Table) -> Result<Vec<u8>> {
    let rows = table.rows();
    let out = Vec::with_capacity(rows * table.columns.len() * 20 + 256);
    let mut w = csv::WriterBuilder::new().from_writer(out);
    w.write_record(table.columns.iter().map(|c| c.name.as_str()))?;
    let mut buf = ryu::Buffer::new();
    for r in 0..rows {
        for c in &table.columns {
            let v = c.values[r];
            let text: &[u8] = if v.is_finite() {
                buf.format_finite(v).as_bytes()
            } else if v.is_nan() {
                b"NaN"
            } else if v > 0.0 {
                b"inf"
            } else {
                b"-inf"
            };
            w.write_field(text)?;
        }
        w.write_record(None::<&[u8]>)?;
    }
    w.into_inner().map_err(|e| anyhow!("writing the CSV: {}", e.error()))
}

/// Files staged under temporary names, renamed into place by [`Staged::commit`].
#[derive(Debug, Default)]
pub struct Staged {
    files: Vec<(PathBuf, PathBuf)>,
}

impl Staged {
    /// Writes `bytes` to a temporary file beside `path`.
    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        let dir = path.parent().unwrap_or(Path::new("."));
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("output");
        let tmp = dir.join(format!(".{name}.partial-{}", std::process::id()));
        let mut f = fs::File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
        f.write_all(bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
        self.files.push((tmp, path.to_path_buf()));
        Ok(())
    }

    /// Renames every staged file to its final name.
    pub fn commit(mut self) -> Result<()> {
        for (tmp, path) in std::mem::take(&mut self.files) {
            fs::rename(&tmp, &path).with_context(|| format!("cannot move {} to {}", tmp.display(), path.display()))?;
        }
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        for (tmp, _) in &self.files {
            let _ = fs::remove_file(tmp);
        }
    }
}

/// Creates `dir` if needed; a path that exists and is not a directory is bad input.
pub fn prepare_out_dir(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::Input(anyhow!("--out {}: exists and is not a directory", dir.display())));
    }
    fs::create_dir_all(dir)
        .with_context(|| format!("--out {}: cannot create the directory", dir.display()))
        .map_err(Failure::Input)
}

/// Stages the three files of a run (renamed into place on commit).
pub fn stage_run(staged: &mut Staged, dir: &Path, scenario: &Scenario, result: &RunOutput) -> Result<()> {
    staged.write(&dir.join("trajectory.csv"), &csv_bytes(&result.table)?)?;
    let json = serde_json::to_string_pretty(&result.metrics).context("serialising metrics")?;
    staged.write(&dir.join("metrics.json"), format!("{json}\n").as_bytes())?;
    staged.write(&dir.join("scenario.toml"), to_toml(&scenario.resolved).as_bytes())?;
    Ok(())
}

/// Writes `trajectory.csv`, `metrics.json` and `scenario.toml` into `dir`.
pub fn write_run(dir: &Path, scenario: &Scenario, result: &RunOutput) -> Result<()> {
    let mut staged = Staged::default();
    stage_run(&mut staged, dir, scenario, result)?;
    staged.commit()
}
