//! `hydroservo sweep-merge`: the directories of `--shard 0/N` … `N-1/N`
//! back into one sweep. Each shard's `sweep.json` says which part it is;
//! the rows are read back exactly, so the merged `samples.csv` and
//! `summary.json` are the unsharded run's, byte for byte.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::anyhow;

use super::outputs::{SweepPages, write_outputs};
use super::results::Summary;
use super::results::{self, Meta, Shard};
use super::sample::Row;
use crate::error::Error;
use crate::staging::{Staged, prepare_out_dir};

fn input(text: String) -> Error {
    Error::Input(anyhow!(text))
}

fn read_meta(dir: &Path) -> Result<Meta, Error> {
    let path = dir.join("sweep.json");
    let text = fs::read_to_string(&path)
        .map_err(|e| input(format!("{}: not a sweep directory (cannot read sweep.json: {e})", dir.display())))?;
    serde_json::from_str(&text).map_err(|e| input(format!("{}: unreadable: {e}", path.display())))
}

/// Why shard `meta` does not belong with `first`, the first shard given:
/// another sweep, another split of it, or another sample count.
fn mismatch(meta: &Meta, first: &Meta) -> Option<String> {
    if meta.fingerprint != first.fingerprint {
        return Some(format!(
            "shard {} of another sweep ({} {}) than shard {} ({} {})",
            meta.shard, meta.name, meta.fingerprint, first.shard, first.name, first.fingerprint
        ));
    }
    if meta.shard.count != first.shard.count {
        return Some(format!(
            "shard {} against {} of sweep {}: {} shards against {}; merge the shards of one split",
            meta.shard, first.shard, meta.name, meta.shard.count, first.shard.count
        ));
    }
    if meta.samples != first.samples {
        return Some(format!(
            "shard {} against {} of sweep {}: {} samples against {}",
            meta.shard, first.shard, meta.name, meta.samples, first.samples
        ));
    }
    None
}

/// Merges `dirs` into `out`, its pages drawn by `pages`; returns what the
/// unsharded sweep's `sweep.json` and `summary.json` hold.
pub fn merge(dirs: &[PathBuf], out: &Path, pages: &dyn SweepPages) -> Result<(Meta, Summary), Error> {
    let mut shards: BTreeMap<u64, (PathBuf, Meta)> = BTreeMap::new();
    let mut first: Option<Meta> = None;
    for dir in dirs {
        let meta = read_meta(dir)?;
        if let Some(f) = &first
            && let Some(why) = mismatch(&meta, f)
        {
            return Err(input(format!("{}: {why} ({})", dir.display(), dirs[0].display())));
        }
        if let Some((other, _)) = shards.get(&meta.shard.index) {
            return Err(input(format!("shard {} given twice: {} and {}", meta.shard, other.display(), dir.display())));
        }
        first.get_or_insert_with(|| meta.clone());
        shards.insert(meta.shard.index, (dir.clone(), meta));
    }
    let Some(first) = first else { return Err(input("sweep-merge: give the shard directories".into())) };
    let count = first.shard.count;
    let missing: Vec<String> =
        (0..count).filter(|i| !shards.contains_key(i)).map(|i| Shard { index: i, count }.to_string()).collect();
    if !missing.is_empty() {
        return Err(input(format!("missing shard(s) {} of sweep {}", missing.join(", "), first.name)));
    }
    let whole = Meta { shard: Shard::WHOLE, first: 0, end: first.samples, ..first.clone() };
    let mut rows: Vec<Row> = Vec::with_capacity(first.samples as usize);
    for (dir, meta) in shards.values() {
        let path = dir.join("samples.csv");
        let bytes = fs::read(&path).map_err(|e| input(format!("{}: cannot read: {e}", path.display())))?;
        let part = results::read_csv(meta, &bytes).map_err(|e| input(format!("{}: {e:#}", path.display())))?;
        let expected: Vec<u64> = (meta.first..meta.end).collect();
        if part.iter().map(|r| r.sample).ne(expected.iter().copied()) {
            return Err(input(format!(
                "{}: shard {} should hold samples {}..{}, it holds {} rows (an interrupted run?)",
                path.display(),
                meta.shard,
                meta.first,
                meta.end,
                part.len()
            )));
        }
        rows.extend(part);
    }
    let _lock = prepare_out_dir(out)?;
    let summary = write_outputs(Staged::default(), out, &whole, &rows, pages).map_err(Error::Run)?;
    Ok((whole, summary))
}
