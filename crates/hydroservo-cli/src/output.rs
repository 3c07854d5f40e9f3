//! Writing results: CSV, JSON and TOML files, each written to a temporary
//! name (`.NAME.partial-PID`) and renamed into place only when the whole set
//! is there, so that a run never leaves a truncated file that looks
//! complete, nor half of a new set beside half of an old one.
//!
//! - On SIGINT or SIGTERM ([`clean_up_on_signals`]) the partial files of
//!   this process are removed and it exits with 128 + the signal (130, 143).
//! - A run into a directory removes the partial files that dead processes
//!   left there ([`prepare_out_dir`]).
//! - [`Staged::commit`] checks every target first (a directory in the way is
//!   named), moves the old files aside, moves the new ones in, and on any
//!   failure puts the old set back.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use anyhow::{Context, Result, anyhow};

use crate::failure::Failure;
use crate::run::{self, Metrics, RunError};
use crate::scenario::{Scenario, to_toml};
use crate::table::Table;

/// The trajectory as CSV: a header row, then one row per sample. Numbers
/// in shortest round-trip form; `NaN`, `inf`, `-inf` for the others. The
/// same bytes as [`run::run_to_csv`] streams.
///
/// Formatting the numbers is most of the time spent outside the
/// simulation, so the rows are formatted directly (no field quoting is
/// needed for numbers) and, for long tables, in parallel chunks.
pub fn csv_bytes(table: &Table) -> Result<Vec<u8>> {
    let rows = table.rows();
    let columns: Vec<&[f64]> = table.columns.iter().map(|c| c.values.as_slice()).collect();
    if columns.iter().any(|c| c.len() != rows) {
        return Err(anyhow!("writing the CSV: columns of unequal length"));
    }
    let mut out = Vec::with_capacity(rows * columns.len() * 20 + 256);
    csv_header(&mut out, table.columns.iter().map(|c| c.name.as_str()));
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
    let mut buf = zmij::Buffer::new();
    for r in start..end {
        csv_row(&mut out, &mut buf, columns.iter().map(|c| c[r]));
    }
    out
}

/// Appends one row: the values separated by commas, then a newline.
#[inline]
pub fn csv_row(out: &mut Vec<u8>, buf: &mut zmij::Buffer, values: impl Iterator<Item = f64>) {
    for (k, v) in values.enumerate() {
        if k > 0 {
            out.push(b',');
        }
        csv_number(out, buf, v);
    }
    out.push(b'\n');
}

/// Appends `v` in shortest round-trip form, or `NaN`, `inf`, `-inf`.
#[inline]
pub fn csv_number(out: &mut Vec<u8>, buf: &mut zmij::Buffer, v: f64) {
    // zmij prints the same shortest round-trip digits as ryu, in the same
    // form (the test below checks), about twice as fast.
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

/// Appends the header row: the names, quoted as RFC 4180 asks when one
/// holds a comma, quote or newline.
pub fn csv_header<'a>(out: &mut Vec<u8>, names: impl Iterator<Item = &'a str>) {
    for (k, name) in names.enumerate() {
        if k > 0 {
            out.push(b',');
        }
        if name.contains([',', '"', '\n', '\r']) {
            out.push(b'"');
            out.extend_from_slice(name.replace('"', "\"\"").as_bytes());
            out.push(b'"');
        } else {
            out.extend_from_slice(name.as_bytes());
        }
    }
    out.push(b'\n');
}

/// The partial files of this process, which a signal removes. Held across a
/// commit, so that a signal never lands between two renames.
static PARTIALS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn partials() -> MutexGuard<'static, Vec<PathBuf>> {
    PARTIALS.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The marker in the names of files that are not outputs yet.
const PARTIAL: &str = ".partial-";

/// On SIGINT or SIGTERM: remove this process's partial files and exit with
/// 128 + the signal. A commit under way finishes first.
///
/// Also restores SIGPIPE's default, as other command-line tools have it: a
/// reader that goes away (`hydroservo list | head -1`) ends the process
/// quietly instead of failing a print.
pub fn clean_up_on_signals() {
    #[cfg(unix)]
    {
        // SAFETY: setting a signal's disposition to its default, before any
        // other thread exists.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        }
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let files = partials();
                for f in files.iter() {
                    let _ = fs::remove_file(f);
                }
                // Exit with the lock held: no other thread makes a new file.
                std::process::exit(128 + signal);
            }
        });
    }
}

/// Files staged under temporary names, renamed into place by [`Staged::commit`].
#[derive(Debug, Default)]
pub struct Staged {
    files: Vec<(PathBuf, PathBuf)>,
}

impl Staged {
    /// The temporary name beside `path`, registered for removal on a signal.
    fn partial(&mut self, path: &Path) -> PathBuf {
        let dir = path.parent().unwrap_or(Path::new("."));
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("output");
        let tmp = dir.join(format!(".{name}{PARTIAL}{}", std::process::id()));
        partials().push(tmp.clone());
        self.files.push((tmp.clone(), path.to_path_buf()));
        tmp
    }

    /// Writes `bytes` to a temporary file beside `path`.
    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        let mut f = self.create(path)?;
        f.write_all(bytes).with_context(|| format!("cannot write {}", path.display()))?;
        // No fsync: the rename alone keeps an interrupted run from leaving a
        // truncated file under the final name. fsync would add durability
        // across a power loss, for outputs a rerun reproduces bit for bit, at
        // about 1 ms per file: a third of a short `run`'s time outside the
        // simulation.
        Ok(())
    }

    /// Creates the temporary file of `path` for the caller to write.
    pub fn create(&mut self, path: &Path) -> Result<fs::File> {
        let tmp = self.partial(path);
        fs::File::create(&tmp).with_context(|| format!("cannot create {} (for {})", tmp.display(), path.display()))
    }

    /// Renames every staged file to its final name, all or none: a target
    /// that is not a file, or any failed rename, leaves the old files as they
    /// were and names the file.
    pub fn commit(mut self) -> Result<()> {
        let mut registry = partials();
        let files = std::mem::take(&mut self.files);
        let result = commit_all(&files);
        registry.retain(|p| !files.iter().any(|(tmp, _)| tmp == p));
        if result.is_err() {
            for (tmp, _) in &files {
                let _ = fs::remove_file(tmp);
            }
        }
        result
    }
}

/// Moves `files` (temporary, final) into place: old files aside first, then
/// the new ones in, then the old ones removed; on failure the old ones back.
fn commit_all(files: &[(PathBuf, PathBuf)]) -> Result<()> {
    for (_, path) in files {
        if let Ok(meta) = fs::symlink_metadata(path)
            && !meta.is_file()
        {
            let what = if meta.is_dir() { "a directory" } else { "not a regular file" };
            return Err(anyhow!("cannot write {}: {what} is in the way (nothing was written)", path.display()));
        }
    }
    let mut aside: Vec<(PathBuf, &Path)> = Vec::new();
    let mut placed: Vec<&Path> = Vec::new();
    let mut moves = || -> Result<()> {
        for (tmp, path) in files {
            // Renaming over an existing file makes ext4 write the new one out
            // first (auto_da_alloc), 1 to 4 ms per megabyte; moving the old
            // file aside first avoids that.
            if path.is_file() {
                let old = path.with_file_name(format!(
                    ".{}.old-{}",
                    path.file_name().and_then(|n| n.to_str()).unwrap_or("output"),
                    std::process::id()
                ));
                fs::rename(path, &old).with_context(|| format!("cannot move the old {} aside", path.display()))?;
                aside.push((old, path));
            }
            fs::rename(tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
            placed.push(path);
        }
        Ok(())
    };
    let result = moves();
    if result.is_err() {
        for path in &placed {
            let _ = fs::remove_file(path);
        }
        for (old, path) in &aside {
            let _ = fs::rename(old, path);
        }
        return result.map_err(|e| e.context("nothing was written"));
    }
    for (old, _) in &aside {
        let _ = fs::remove_file(old);
    }
    Ok(())
}

impl Drop for Staged {
    fn drop(&mut self) {
        if self.files.is_empty() {
            return;
        }
        let mut registry = partials();
        for (tmp, _) in &self.files {
            let _ = fs::remove_file(tmp);
        }
        registry.retain(|p| !self.files.iter().any(|(tmp, _)| tmp == p));
    }
}

/// Creates `dir` if needed; a path that exists and is not a directory is bad
/// input, and so is one that cannot be written (probed now, not after the
/// simulation). Partial files left there by processes that no longer run
/// are removed.
pub fn prepare_out_dir(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::Input(anyhow!("--out {}: exists and is not a directory", dir.display())));
    }
    fs::create_dir_all(dir)
        .with_context(|| format!("--out {}: cannot create the directory", dir.display()))
        .map_err(Failure::Input)?;
    let probe = dir.join(format!(".hydroservo-probe{PARTIAL}{}", std::process::id()));
    fs::write(&probe, b"")
        .with_context(|| format!("--out {}: cannot write there", dir.display()))
        .map_err(Failure::Input)?;
    let _ = fs::remove_file(&probe);
    remove_stale_partials(dir, 3);
    Ok(())
}

/// Removes `.NAME.partial-PID` and `.NAME.old-PID` files of dead processes
/// in `dir` and its subdirectories, `depth` levels down. Only where
/// `/proc` tells which processes run.
fn remove_stale_partials(dir: &Path, depth: usize) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let Ok(kind) = entry.file_type() else { continue };
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        if kind.is_dir() && depth > 0 {
            remove_stale_partials(&entry.path(), depth - 1);
        } else if kind.is_file() && name.starts_with('.') {
            let pid = [PARTIAL, ".old-"]
                .iter()
                .find_map(|marker| name.rsplit_once(marker))
                .and_then(|(_, pid)| pid.parse::<u32>().ok());
            if let Some(pid) = pid
                && pid != std::process::id()
                && !Path::new("/proc").join(pid.to_string()).exists()
            {
                let _ = fs::remove_file(entry.path());
            }
        }
    }
}

/// Stages the three files of a finished run (renamed into place on commit).
pub fn stage_run(staged: &mut Staged, dir: &Path, scenario: &Scenario, result: &run::RunOutput) -> Result<()> {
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
pub fn write_run(dir: &Path, scenario: &Scenario, result: &run::RunOutput) -> Result<()> {
    let mut staged = Staged::default();
    stage_run(&mut staged, dir, scenario, result)?;
    staged.commit()
}

/// Runs `scenario` into `dir`: `trajectory.csv` is streamed as the samples
/// are simulated, then `metrics.json` and `scenario.toml` are written and
/// the three move into place together. Memory does not grow with the
/// duration.
pub fn run_into(dir: &Path, scenario: &Scenario) -> Result<(Metrics, std::time::Duration), RunError> {
    let mut staged = Staged::default();
    let path = dir.join("trajectory.csv");
    let mut file = staged.create(&path).map_err(RunError::Write)?;
    let (metrics, elapsed) = run::run_to_csv(scenario, &mut file, &path.display().to_string())?;
    drop(file);
    stage_metrics(&mut staged, dir, scenario, &metrics).map_err(RunError::Write)?;
    staged.commit().map_err(RunError::Write)?;
    Ok((metrics, elapsed))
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
