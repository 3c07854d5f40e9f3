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
///
/// Formatting the numbers is most of the time a `run` spends outside the
/// simulation, so the rows are formatted directly (no field quoting is
/// needed for numbers) and, for long tables, in parallel chunks.
pub fn csv_bytes(table: &Table) -> Result<Vec<u8>> {
    let rows = table.rows();
    let columns: Vec<&[f64]> = table.columns.iter().map(|c| c.values.as_slice()).collect();
    if columns.iter().any(|c| c.len() != rows) {
        return Err(anyhow!("writing the CSV: columns of unequal length"));
    }
    let mut out = Vec::with_capacity(rows * columns.len() * 20 + 256);
    for (k, c) in table.columns.iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        csv_field(&mut out, &c.name);
    }
    out.push(b'\n');
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(4);
    let threads = if rows >= ROWS_PER_THREAD { threads.min(rows / ROWS_PER_THREAD).max(1) } else { 1 };
    let bounds: Vec<usize> = (0..=threads).map(|k| k * rows / threads).collect();
    let chunks: Vec<Vec<u8>> = std::thread::scope(|scope| {
        let handles: Vec<_> = bounds[1..]
            .iter()
            .zip(&bounds)
            .skip(1)
            .map(|(&end, &start)| {
                let columns = &columns;
                scope.spawn(move || csv_rows(columns, start, end))
            })
            .collect();
        let mut chunks = vec![csv_rows(&columns, bounds[0], bounds[1])];
        chunks.extend(handles.into_iter().map(|h| h.join().unwrap_or_default()));
        chunks
    });
    for c in chunks {
        out.extend_from_slice(&c);
    }
    Ok(out)
}

/// Below this many rows per thread, spawning costs more than it saves.
const ROWS_PER_THREAD: usize = 1500;

fn csv_rows(columns: &[&[f64]], start: usize, end: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity((end - start) * columns.len() * 20);
    // zmij prints the same shortest round-trip digits as ryu, in the same
    // form (the test below checks), about twice as fast.
    let mut buf = zmij::Buffer::new();
    for r in start..end {
        for (k, c) in columns.iter().enumerate() {
            if k > 0 {
                out.push(b',');
            }
            let v = c[r];
            let text: &[u8] = if v.is_finite() {
                buf.format_finite(v).as_bytes()
            } else if v.is_nan() {
                b"NaN"
            } else if v > 0.0 {
                b"inf"
            } else {
                b"-inf"
            };
            out.extend_from_slice(text);
        }
        out.push(b'\n');
    }
    out
}

/// A header field, quoted as RFC 4180 asks when it holds a comma, quote or newline.
fn csv_field(out: &mut Vec<u8>, name: &str) {
    if name.contains([',', '"', '\n', '\r']) {
        out.push(b'"');
        out.extend_from_slice(name.replace('"', "\"\"").as_bytes());
        out.push(b'"');
    } else {
        out.extend_from_slice(name.as_bytes());
    }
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
        // No fsync: the rename alone keeps an interrupted run from leaving a
        // truncated file under the final name. fsync would add durability
        // across a power loss, for outputs a rerun reproduces bit for bit, at
        // about 1 ms per file: a third of a short `run`'s time outside the
        // simulation.
        self.files.push((tmp, path.to_path_buf()));
        Ok(())
    }

    /// Renames every staged file to its final name.
    pub fn commit(mut self) -> Result<()> {
        for (tmp, path) in std::mem::take(&mut self.files) {
            // Renaming over an existing file makes ext4 write the new one out
            // first (auto_da_alloc), 1 to 4 ms per megabyte; removing the old
            // file first avoids that. In between there is no file, never a
            // truncated one.
            if path.is_file() {
                let _ = fs::remove_file(&path);
            }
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
        .map_err(Failure::Input)?;
    // Find an unwritable directory now, not after the simulation.
    let probe = dir.join(format!(".hydroservo-probe-{}", std::process::id()));
    fs::write(&probe, b"")
        .with_context(|| format!("--out {}: cannot write there", dir.display()))
        .map_err(Failure::Input)?;
    let _ = fs::remove_file(&probe);
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Quantity;

    /// The same bytes as the `csv` crate writes, whichever way the rows are split.
    #[test]
    fn csv_matches_the_csv_crate() {
        for rows in [0usize, 1, 7, 5000] {
            let mut t = Table::default();
            t.push(Quantity::Time, None, (0..rows).map(|k| k as f64 * 1e-3).collect());
            let odd = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 1e-300, 123456789.125];
            t.push(Quantity::Error, Some(0), (0..rows).map(|k| odd[k % odd.len()] * (k as f64 + 0.5)).collect());
            // Magnitudes from 1e-12 to 1e12, where the two printers' exponent forms could differ.
            t.push(
                Quantity::Position,
                Some(0),
                (0..rows).map(|k| (k as f64 * 0.37).sin() * 10f64.powi(k as i32 % 25 - 12)).collect(),
            );
            let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
            w.write_record(t.columns.iter().map(|c| c.name.as_str())).unwrap();
            let mut buf = ryu::Buffer::new();
            for r in 0..rows {
                let fields: Vec<String> = t
                    .columns
                    .iter()
                    .map(|c| {
                        let v = c.values[r];
                        if v.is_finite() {
                            buf.format_finite(v).to_string()
                        } else if v.is_nan() {
                            "NaN".into()
                        } else if v > 0.0 {
                            "inf".into()
                        } else {
                            "-inf".into()
                        }
                    })
                    .collect();
                w.write_record(&fields).unwrap();
            }
            assert_eq!(csv_bytes(&t).unwrap(), w.into_inner().unwrap(), "{rows} rows");
        }
    }
}
