//! `sweep`: the samples of a plan run on worker threads, in blocks, each
//! keeping only its row (its values and metrics), so that memory does not
//! grow with the trajectories; then the sweep's files.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::anyhow;
use rayon::prelude::*;

use super::outputs::{SweepPages, write_outputs};
use super::plan::{self, Plan};
use super::results::{Meta, Shard, Summary, summarise};
use super::sample::{Keep, Row, run_sample};
use crate::error::Error;
use crate::interrupt::{self, Interrupted};
use crate::progress::Progress;
use crate::staging::{Staged, prepare_out_dir};
use crate::workers::pool;

/// Samples collected at a time: large enough that the threads rarely wait
/// for the slowest sample of a block.
const ROWS_PER_BLOCK: u64 = 4096;

/// Runs samples `[first, end)` of `plan` on `jobs` threads, in sample order;
/// kept samples go in directory `samples`, one directory each.
pub fn run_samples(
    plan: &Plan,
    first: u64,
    end: u64,
    jobs: Option<usize>,
    keep: Keep,
    samples: &Path,
    progress: &dyn Progress,
) -> Result<Vec<Row>, Error> {
    let pool = pool(jobs)?;
    progress.start(end - first, "sweep");
    progress.message("0 failed");
    let failed = AtomicU64::new(0);
    let mut rows = Vec::with_capacity((end - first) as usize);
    // In blocks, so that collecting never holds a second copy of all rows.
    let mut block = first;
    while block < end {
        let block_end = end.min(block + ROWS_PER_BLOCK);
        let part: anyhow::Result<Vec<Row>> = pool.install(|| {
            (block..block_end)
                .into_par_iter()
                .map(|i| {
                    if interrupt::requested() {
                        return Err(Interrupted.into());
                    }
                    let row = run_sample(plan, i, keep, samples)?;
                    if row.status.failed() {
                        let n = failed.fetch_add(1, Ordering::Relaxed) + 1;
                        progress.message(&format!("{n} failed"));
                    }
                    progress.advance();
                    Ok(row)
                })
                .collect()
        });
        rows.extend(part.map_err(Error::Run)?);
        block = block_end;
    }
    progress.finish();
    Ok(rows)
}

/// What a sweep is asked to do.
#[derive(Debug, Clone)]
pub struct Options {
    /// The sweep file, or
    pub file: Option<PathBuf>,
    /// a built-in sweep, or
    pub preset: Option<String>,
    /// the sweep file's text, with its origin for messages (a Python dict).
    pub text: Option<(String, String)>,
    /// Output directory; `None` writes nothing.
    pub out: Option<PathBuf>,
    /// Worker threads; `None` for one per core.
    pub jobs: Option<usize>,
    /// The part of the samples to run.
    pub shard: Shard,
    /// Which samples keep their files (needs `out`).
    pub keep: Keep,
}

/// A finished sweep: what `sweep.json`, `samples.csv` and `summary.json` hold.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// `sweep.json`.
    pub meta: Meta,
    /// `samples.csv`, one row per sample in sample order.
    pub rows: Vec<Row>,
    /// `summary.json`.
    pub summary: Summary,
    /// The plan's warnings, said at the start ([`Progress::warn`]).
    pub warnings: Vec<String>,
}

/// `hydroservo sweep`: reads and checks the sweep, runs its samples, writes
/// its files (with the pages `pages` draws) into `opts.out`.
pub fn sweep(opts: &Options, progress: &dyn Progress, pages: &dyn SweepPages) -> Result<Outcome, Error> {
    if opts.keep != Keep::None && opts.out.is_none() {
        return Err(Error::Input(anyhow!("keep_trajectories needs out, the directory to keep them in")));
    }
    let (text, origin, name, dir) = match &opts.text {
        Some((text, origin)) => (text.clone(), origin.clone(), "sweep".to_string(), PathBuf::from(".")),
        None => plan::load_text(opts.file.as_deref(), opts.preset.as_deref())?,
    };
    let plan = plan::prepare(&text, &origin, &name, &dir)?;
    for w in &plan.warnings {
        progress.warn(w);
    }
    let mut meta = Meta::new(&plan, opts.shard);
    meta.file = opts.file.as_ref().map(|p| p.display().to_string());
    meta.preset = opts.preset.clone();
    let Some(out) = &opts.out else {
        let rows = run_samples(&plan, meta.first, meta.end, opts.jobs, Keep::None, Path::new("."), progress)?;
        let summary = summarise(&meta, &rows);
        return Ok(Outcome { meta, rows, summary, warnings: plan.warnings });
    };
    let _lock = prepare_out_dir(out)?;
    // The kept samples go into a staged `samples/`, which replaces the old
    // one only when the whole sweep is written: an interrupted or failed
    // sweep leaves the earlier sweep's samples as they were.
    let mut staged = Staged::default();
    let samples = if opts.keep == Keep::None {
        staged.remove(&out.join("samples"));
        out.join("samples")
    } else {
        staged.dir(&out.join("samples")).map_err(Error::Run)?
    };
    let rows = run_samples(&plan, meta.first, meta.end, opts.jobs, opts.keep, &samples, progress)?;
    let summary = write_outputs(staged, out, &meta, &rows, pages).map_err(Error::Run)?;
    Ok(Outcome { meta, rows, summary, warnings: plan.warnings })
}

/// What to say of a sweep none of whose samples ran to the end, if so:
/// the counts, and where the reasons are (`out`'s `samples.csv`).
pub fn none_ran(summary: &Summary, out: Option<&Path>) -> Option<String> {
    (summary.samples > 0 && summary.ok == 0).then(|| {
        let why = match out {
            Some(out) => format!("{}/samples.csv's detail column says why", out.display()),
            None => "the detail column of the samples says why".into(),
        };
        format!(
            "no sample of the {} ran to the end ({} diverged, {} invalid): {why}",
            summary.samples, summary.diverged, summary.invalid
        )
    })
}
