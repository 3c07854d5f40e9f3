//! Writing results all or nothing: every file is written to a temporary
//! name (`.NAME.partial-PID`) and renamed into place only when the whole set
//! is there, so that a run never leaves a truncated file that looks
//! complete, nor half of a new set beside half of an old one.
//!
//! - [`with_partials_removed`] removes the partial files of this process
//!   (the command line calls it on SIGINT and SIGTERM before exiting).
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

use crate::error::Error;

/// The partial files of this process, which a signal removes. Held across a
/// commit, so that a signal never lands between two renames.
static PARTIALS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn partials() -> MutexGuard<'static, Vec<PathBuf>> {
    PARTIALS.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The marker in the names of files that are not outputs yet.
const PARTIAL: &str = ".partial-";

/// Runs `f` with this process's partial files removed and no new one
/// made meanwhile: a signal handler that exits calls it, so that a commit
/// under way finishes first and no partial file outlives the process.
pub fn with_partials_removed<R>(f: impl FnOnce() -> R) -> R {
    let files = partials();
    for path in files.iter() {
        let _ = fs::remove_file(path);
    }
    // `f` runs with the lock held: no other thread makes a new file.
    f()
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
pub fn prepare_out_dir(dir: &Path) -> Result<(), Error> {
    if dir.exists() && !dir.is_dir() {
        return Err(Error::Input(anyhow!("--out {}: exists and is not a directory", dir.display())));
    }
    fs::create_dir_all(dir)
        .with_context(|| format!("--out {}: cannot create the directory", dir.display()))
        .map_err(Error::Input)?;
    let probe = dir.join(format!(".hydroservo-probe{PARTIAL}{}", std::process::id()));
    fs::write(&probe, b"")
        .with_context(|| format!("--out {}: cannot write there", dir.display()))
        .map_err(Error::Input)?;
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
