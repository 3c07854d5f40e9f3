//! A sweep directory's files: `sweep.json`, `samples.csv`, `summary.json`,
//! and, for a whole sweep, the pages that [`SweepPages`] draws (figures and
//! `sweep.html`), all staged and moved into place together.

use std::io::BufWriter;
use std::path::Path;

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

/// Writes a sweep directory with what `staged` already holds (the kept
/// samples): `sweep.json`, `samples.csv`, `summary.json`, and for a whole
/// sweep the pages. A shard's directory has no pages: an earlier sweep's
/// `sweep.html` and `figures/` there go, so that the directory holds one
/// sweep's files.
pub fn write_outputs(
    mut staged: Staged,
    out: &Path,
    meta: &Meta,
    rows: &[Row],
    pages: &dyn SweepPages,
) -> anyhow::Result<Summary> {
    let summary = results::summarise(meta, rows);
    if meta.shard == Shard::WHOLE {
        pages.stage(&mut staged, out, meta, &summary, rows)?;
    } else {
        staged.remove(&out.join("figures"));
        staged.remove(&out.join("sweep.html"));
    }
    staged.write(&out.join("sweep.json"), meta.json()?.as_bytes())?;
    staged.write(&out.join("summary.json"), summary.json()?.as_bytes())?;
    // Streamed to its temporary name rather than built in memory: at
    // 100,000 samples it is the largest thing a sweep holds.
    let csv = staged.create(&out.join("samples.csv"))?;
    results::write_csv(meta, rows, BufWriter::new(csv))?;
    staged.commit()?;
    Ok(summary)
}
