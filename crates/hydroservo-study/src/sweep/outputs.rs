//! A sweep directory's files: `sweep.json`, `samples.csv`, `summary.json`,
//! and, for a whole sweep, the pages that [`SweepPages`] draws (figures and
//! `sweep.html`), all staged and moved into place together.

use std::fs::{self, File};
use std::io::BufWriter;
use std::path::Path;

use anyhow::Context;

use super::results::{self, Meta, Shard, Summary};
use super::sample::Row;
use crate::staging::Staged;

/// What draws a whole sweep's pages (the figures and `sweep.html`);
/// `hydroservo-report` has the one the command line uses.
pub trait SweepPages: Sync {
    /// Stages the pages of a whole sweep into `out`.
    fn stage(
        &self,
        staged: &mut Staged,
        out: &Path,
        meta: &Meta,
        summary: &Summary,
        rows: &[Row],
    ) -> anyhow::Result<()>;
}

/// Draws no pages: the sweep's data files alone.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoPages;

impl SweepPages for NoPages {
    fn stage(&self, _: &mut Staged, _: &Path, _: &Meta, _: &Summary, _: &[Row]) -> anyhow::Result<()> {
        Ok(())
    }
}

/// Writes a sweep directory: `sweep.json`, `samples.csv`, `summary.json`,
/// and for a whole sweep the pages.
pub fn write_outputs(out: &Path, meta: &Meta, rows: &[Row], pages: &dyn SweepPages) -> anyhow::Result<Summary> {
    let summary = results::summarise(meta, rows);
    let mut staged = Staged::default();
    if meta.shard == Shard::WHOLE {
        pages.stage(&mut staged, out, meta, &summary, rows)?;
    }
    staged.write(&out.join("sweep.json"), meta.json()?.as_bytes())?;
    staged.write(&out.join("summary.json"), summary.json()?.as_bytes())?;
    // Streamed to its temporary name rather than built in memory: at
    // 100,000 samples it is the largest thing a sweep holds.
    let csv = out.join("samples.csv");
    let tmp = out.join(format!(".samples.csv.partial-{}", std::process::id()));
    let written = File::create(&tmp)
        .with_context(|| format!("cannot create {}", tmp.display()))
        .and_then(|f| results::write_csv(meta, rows, BufWriter::new(f)))
        .and_then(|()| staged.commit())
        .and_then(|()| {
            fs::rename(&tmp, &csv).with_context(|| format!("cannot move {} to {}", tmp.display(), csv.display()))
        });
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written.map(|()| summary)
}
