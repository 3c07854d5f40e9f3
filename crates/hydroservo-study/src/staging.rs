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
//! - A whole directory can be staged ([`Staged::dir`]: a sweep's kept
//!   samples, its figures), and an old output that the new set does not
//!   have can be removed with it ([`Staged::remove`]), so that after a
//!   commit the directory holds one run's files and nothing of an earlier one.
//! - [`prepare_out_dir`] locks the directory for the run ([`OutDirLock`]):
//!   a second process writing into it is refused, naming the first.

use std::fs;
use std::io::{Read, Seek, Write};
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
        // A staged directory can still gain an entry while it is removed:
        // a worker that had its temporary name before the lock was taken
        // creates that one file, then waits on the lock. Removing again
        // takes it.
        for _ in 0..20 {
            remove_any(path);
            if fs::symlink_metadata(path).is_err() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }
    // `f` runs with the lock held: no other thread makes a new file.
    f()
}

/// Removes a file or a directory with everything in it; what is not there
/// is no error.
fn remove_any(path: &Path) {
    match fs::symlink_metadata(path) {
        Ok(meta) if meta.is_dir() => {
            let _ = fs::remove_dir_all(path);
        }
        Ok(_) => {
            let _ = fs::remove_file(path);
        }
        Err(_) => {}
    }
}

/// Files and directories staged under temporary names, renamed into place
/// by [`Staged::commit`], and old outputs that the commit removes.
#[derive(Debug, Default)]
pub struct Staged {
    /// `(temporary, final)`: a file, or a directory staged whole.
    files: Vec<(PathBuf, PathBuf)>,
    /// Old outputs the new set does not have.
    removals: Vec<PathBuf>,
}

impl Staged {
    /// The temporary name beside `path`, registered for removal on a signal.
    /// A target staged again replaces what was staged for it before: the
    /// last write wins, and the commit moves one file into place.
    fn partial(&mut self, path: &Path) -> PathBuf {
        let dir = path.parent().unwrap_or(Path::new("."));
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("output");
        let tmp = dir.join(format!(".{name}{PARTIAL}{}", std::process::id()));
        let mut registry = partials();
        if let Some(k) = self.files.iter().position(|(_, target)| target == path) {
            let (old, _) = self.files.remove(k);
            remove_any(&old);
            registry.retain(|p| *p != old);
        }
        registry.push(tmp.clone());
        self.files.push((tmp.clone(), path.to_path_buf()));
        tmp
    }

    /// Stages the directory `path` whole: returns the empty temporary
    /// directory to fill, which the commit puts in the place of `path` (an
    /// old directory there goes, with every file in it).
    pub fn dir(&mut self, path: &Path) -> Result<PathBuf> {
        let tmp = self.partial(path);
        remove_any(&tmp);
        fs::create_dir_all(&tmp)
            .with_context(|| format!("cannot create {} (for {})", tmp.display(), path.display()))?;
        Ok(tmp)
    }

    /// Removes the old output `path` (a file or a directory) on commit,
    /// unless something new is staged there; a failed commit keeps it.
    pub fn remove(&mut self, path: &Path) {
        self.removals.push(path.to_path_buf());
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
        let removals: Vec<PathBuf> = std::mem::take(&mut self.removals)
            .into_iter()
            .filter(|r| !files.iter().any(|(_, target)| target == r))
            .collect();
        let result = commit_all(&files, &removals);
        registry.retain(|p| !files.iter().any(|(tmp, _)| tmp == p));
        if result.is_err() {
            for (tmp, _) in &files {
                remove_any(tmp);
            }
        }
        result
    }
}

/// The name an old output has while a commit replaces it.
fn aside_name(path: &Path) -> PathBuf {
    path.with_file_name(format!(
        ".{}.old-{}",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("output"),
        std::process::id()
    ))
}

/// Moves `files` (temporary, final) into place and `removals` out of it:
/// old outputs aside first, then the new ones in, then the old ones
/// removed; on failure the old ones back.
fn commit_all(files: &[(PathBuf, PathBuf)], removals: &[PathBuf]) -> Result<()> {
    for (tmp, path) in files {
        let staged_dir = tmp.is_dir();
        if let Ok(meta) = fs::symlink_metadata(path)
            && (meta.is_dir() != staged_dir || meta.file_type().is_symlink())
        {
            let what = match (meta.is_dir(), staged_dir) {
                (true, false) => "a directory",
                (false, true) => "a file",
                _ => "not a regular file",
            };
            return Err(anyhow!("cannot write {}: {what} is in the way (nothing was written)", path.display()));
        }
    }
    let mut aside: Vec<(PathBuf, &Path)> = Vec::new();
    let mut placed: Vec<&Path> = Vec::new();
    let mut moves = || -> Result<()> {
        let targets = files.iter().map(|(tmp, path)| (Some(tmp), path)).chain(removals.iter().map(|r| (None, r)));
        for (tmp, path) in targets {
            // Renaming over an existing file makes ext4 write the new one out
            // first (auto_da_alloc), 1 to 4 ms per megabyte; moving the old
            // file aside first avoids that. A directory cannot be renamed
            // over a full one at all.
            if fs::symlink_metadata(path).is_ok() {
                let old = aside_name(path);
                remove_any(&old);
                fs::rename(path, &old).with_context(|| format!("cannot move the old {} aside", path.display()))?;
                aside.push((old, path));
            }
            if let Some(tmp) = tmp {
                fs::rename(tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
                placed.push(path);
            }
        }
        Ok(())
    };
    let result = moves();
    if result.is_err() {
        for path in &placed {
            remove_any(path);
        }
        for (old, path) in &aside {
            let _ = fs::rename(old, path);
        }
        return result.map_err(|e| e.context("nothing was written"));
    }
    for (old, _) in &aside {
        remove_any(old);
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
            remove_any(tmp);
        }
        registry.retain(|p| !self.files.iter().any(|(tmp, _)| tmp == p));
    }
}

/// The lock file of an output directory.
const LOCK: &str = ".hydroservo.lock";

/// An output directory locked for one process: a second run into it is
/// refused until this is dropped (or the process ends, however it ends:
/// the lock is the kernel's, on the open file). Dropped, it removes the
/// lock file, so that a finished run leaves only its outputs.
#[derive(Debug)]
#[must_use = "the directory is locked only while this is held"]
pub struct OutDirLock {
    file: fs::File,
    path: PathBuf,
}

impl Drop for OutDirLock {
    fn drop(&mut self) {
        // Removed while still locked: one that opened it meanwhile finds,
        // once it has the lock, that the name is no longer its file, and
        // starts again (see `lock`).
        let _ = fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

/// Whether `file` is still the one named `path` (not removed by the
/// process that held it before).
fn still_named(file: &fs::File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

/// Locks `dir` for this process, or names the process that holds it.
fn lock(dir: &Path) -> Result<OutDirLock, Error> {
    let path = dir.join(LOCK);
    for _ in 0..8 {
        let mut file = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .with_context(|| format!("--out {}: cannot create the lock file {LOCK}", dir.display()))
            .map_err(Error::Input)?;
        match file.try_lock() {
            Ok(()) if still_named(&file, &path) => {
                // Who holds it, for the message of the next one; the lock is what counts.
                let _ = file.set_len(0);
                let _ = file.rewind();
                let _ = write!(file, "{}", std::process::id());
                return Ok(OutDirLock { file, path });
            }
            // The holder removed it as we opened it: take the new one.
            Ok(()) => continue,
            Err(fs::TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let who = match holder.trim() {
                    "" => "another process".to_string(),
                    pid => format!("process {pid}"),
                };
                return Err(Error::Input(anyhow!(
                    "--out {}: {who} is writing there now; wait for it to finish, or write into another directory",
                    dir.display()
                )));
            }
            Err(fs::TryLockError::Error(e)) => {
                return Err(Error::Input(anyhow!("--out {}: cannot lock {LOCK}: {e}", dir.display())));
            }
        }
    }
    Err(Error::Input(anyhow!(
        "--out {}: the lock file {LOCK} keeps changing; another process is starting there",
        dir.display()
    )))
}

/// Creates `dir` if needed and locks it for this process ([`OutDirLock`],
/// held until the outputs are in place); a path that exists and is not a
/// directory is bad input, and so is one that cannot be written (probed
/// now, not after the simulation), or one that another process writes
/// into. Partial files left there by processes that no longer run are
/// removed.
pub fn prepare_out_dir(dir: &Path) -> Result<OutDirLock, Error> {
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
    let lock = lock(dir)?;
    remove_stale_partials(dir, 3);
    Ok(lock)
}

/// Removes `.NAME.partial-PID` and `.NAME.old-PID` files and directories
/// of dead processes in `dir` and its subdirectories, `depth` levels down.
/// Only where `/proc` tells which processes run.
fn remove_stale_partials(dir: &Path, depth: usize) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let Ok(kind) = entry.file_type() else { continue };
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let pid = [PARTIAL, ".old-"]
            .iter()
            .find_map(|marker| name.strip_prefix('.')?.rsplit_once(marker))
            .and_then(|(_, pid)| pid.parse::<u32>().ok());
        match pid {
            Some(pid)
                if pid != std::process::id()
                    && !Path::new("/proc").join(pid.to_string()).exists()
                    && (kind.is_dir() || kind.is_file()) =>
            {
                remove_any(&entry.path());
            }
            Some(_) => {}
            None if kind.is_dir() && depth > 0 => remove_stale_partials(&entry.path(), depth - 1),
            None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A target staged twice is written once, with the last bytes; a
    /// staged directory replaces the old one whole; a removal takes an old
    /// output that the new set lacks, and a failed commit keeps it.
    #[test]
    fn duplicates_directories_and_removals_commit_all_or_none() {
        let t = tempfile::tempdir().unwrap();
        let out = t.path();
        fs::create_dir_all(out.join("figures")).unwrap();
        fs::write(out.join("figures/stale.png"), b"old").unwrap();
        fs::write(out.join("sweep.html"), b"old page").unwrap();

        let mut staged = Staged::default();
        staged.write(&out.join("a.txt"), b"first").unwrap();
        staged.write(&out.join("a.txt"), b"second").unwrap();
        let figures = staged.dir(&out.join("figures")).unwrap();
        fs::write(figures.join("new.png"), b"new").unwrap();
        staged.remove(&out.join("sweep.html"));
        staged.remove(&out.join("a.txt")); // staged anew: not removed
        staged.commit().unwrap();
        assert_eq!(fs::read(out.join("a.txt")).unwrap(), b"second");
        assert_eq!(fs::read(out.join("figures/new.png")).unwrap(), b"new");
        assert!(!out.join("figures/stale.png").exists() && !out.join("sweep.html").exists());
        let names: Vec<String> =
            fs::read_dir(out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        assert_eq!(names.len(), 2, "no partial or old file left: {names:?}");

        // A file in the way of a staged directory: nothing changes.
        fs::write(out.join("samples"), b"a file").unwrap();
        let mut staged = Staged::default();
        staged.write(&out.join("a.txt"), b"third").unwrap();
        staged.dir(&out.join("samples")).unwrap();
        staged.remove(&out.join("figures"));
        let e = staged.commit().unwrap_err().to_string();
        assert!(e.contains("samples: a file is in the way"), "{e}");
        assert_eq!(fs::read(out.join("a.txt")).unwrap(), b"second");
        assert!(out.join("figures/new.png").exists());
        let names: Vec<String> =
            fs::read_dir(out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        assert_eq!(names.len(), 3, "{names:?}");
    }
}
