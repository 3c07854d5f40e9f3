//! Writing results: CSV, JSON and TOML files, each written to a temporary
//! name and renamed into place, so that an interrupted run never leaves a
//! truncated file that looks complete.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::run::Table;

/// The trajectory as CSV: a header row, then one row per sample.
pub fn csv_bytes(table: &Table) -> Vec<u8> {
    let rows = table.rows();
    let mut out = Vec::with_capacity(rows * table.columns.len() * 20 + 256);
    let header: Vec<&str> = table.columns.iter().map(|(n, _)| n.as_str()).collect();
    out.extend_from_slice(header.join(",").as_bytes());
    out.push(b'\n');
    let mut buf = ryu::Buffer::new();
    for r in 0..rows {
        for (j, (_, col)) in table.columns.iter().enumerate() {
            if j > 0 {
                out.push(b',');
            }
            let v = col[r];
            if v.is_finite() {
                out.extend_from_slice(buf.format_finite(v).as_bytes());
            } else if v.is_nan() {
                out.extend_from_slice(b"NaN");
            } else {
                out.extend_from_slice(if v > 0.0 { b"inf" } else { b"-inf" });
            }
        }
        out.push(b'\n');
    }
    out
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
