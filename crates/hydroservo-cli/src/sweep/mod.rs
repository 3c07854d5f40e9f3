//! `hydroservo sweep` and `sweep-merge`: Monte-Carlo and grid studies of a
//! scenario.
//!
//! - [`spec`]: the sweep file (keys, distributions, limits);
//! - [`plan`]: the base scenario and every varied key checked up front;
//! - [`draw`]: sample `i`'s values and noise seed, functions of `(seed, i)`;
//! - [`sample`]: one sample built through the scenario module and run;
//! - [`results`]: `sweep.json`, `samples.csv`, `summary.json`;
//! - [`merge`]: shards back into one sweep;
//! - [`figures`], [`report`]: the CDFs, the sensitivities and `sweep.html`;
//! - [`presets`]: the built-in sweeps.
//!
//! Samples run on a rayon pool; each keeps only its row (its values and
//! metrics), so memory does not grow with the trajectories: the runs in
//! flight hold the only trajectories unless `--keep-trajectories` writes
//! them out.

pub mod draw;
pub mod figures;
pub mod merge;
pub mod plan;
pub mod presets;
pub mod report;
pub mod results;
pub mod sample;
pub mod spec;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use std::fs::{self, File};
use std::io::BufWriter;

use anyhow::{Context, anyhow};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::failure::Failure;
use crate::output::{Staged, prepare_out_dir};
use plan::Plan;
use results::{Meta, Shard, Summary};
use sample::{Keep, Row, run_sample};

/// Options of `sweep`.
#[derive(Debug, Clone)]
pub struct Options {
    /// The sweep file, or
    pub file: Option<PathBuf>,
    /// a built-in sweep.
    pub preset: Option<String>,
    pub out: PathBuf,
    /// Worker threads; `None` for one per core.
    pub jobs: Option<usize>,
    pub shard: Shard,
    pub keep: Keep,
    /// No progress bar, no summary.
    pub quiet: bool,
}

/// Samples collected at a time: large enough that the threads rarely wait
/// for the slowest sample of a block.
const ROWS_PER_BLOCK: u64 = 4096;

/// Runs samples `[first, end)` of `plan` on `jobs` threads, in sample order.
pub fn run_samples(
    plan: &Plan,
    first: u64,
    end: u64,
    jobs: Option<usize>,
    keep: Keep,
    out: &Path,
    quiet: bool,
) -> Result<Vec<Row>, Failure> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| Failure::Run(anyhow!("cannot start the worker threads: {e}")))?;
    let bar = ProgressBar::new(end - first);
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{prefix:>8} [{bar:30}] {pos}/{len} {msg} ({eta} left)")
            .map_err(|e| Failure::Run(e.into()))?
            .progress_chars("=> "),
    );
    bar.set_prefix("sweep");
    bar.set_message("0 failed");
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
                    let row = run_sample(plan, i, keep, out)?;
                    if row.status.failed() {
                        let n = failed.fetch_add(1, Ordering::Relaxed) + 1;
                        bar.set_message(format!("{n} failed"));
                    }
                    bar.inc(1);
                    Ok(row)
                })
                .collect()
        });
        rows.extend(part.map_err(Failure::Run)?);
        block = block_end;
    }
    bar.finish_and_clear();
    Ok(rows)
}

/// Writes a sweep directory: `sweep.json`, `samples.csv`, `summary.json`,
/// and for a whole sweep the figures and `sweep.html`.
pub fn write_outputs(out: &Path, meta: &Meta, rows: &[Row]) -> anyhow::Result<Summary> {
    let summary = results::summarise(meta, rows);
    let mut staged = Staged::default();
    if meta.shard == Shard::WHOLE {
        let figs = figures::figures(meta, rows);
        let dir = out.join("figures");
        std::fs::create_dir_all(&dir).map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
        let rendered: Vec<anyhow::Result<(Vec<u8>, String)>> =
            figs.par_iter().map(|f| Ok((f.figure.png()?, f.figure.svg()?))).collect();
        for (f, r) in figs.iter().zip(rendered) {
            let (png, svg) = r?;
            staged.write(&dir.join(format!("{}.png", f.stem)), &png)?;
            staged.write(&dir.join(format!("{}.svg", f.stem)), svg.as_bytes())?;
        }
        staged.write(&out.join("sweep.html"), report::render(meta, &summary, rows, &figs).as_bytes())?;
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

/// `hydroservo sweep`.
pub fn sweep(opts: &Options) -> Result<(), Failure> {
    let start = Instant::now();
    let (text, origin, name, dir) = plan::load_text(opts.file.as_deref(), opts.preset.as_deref())?;
    let plan = plan::prepare(&text, &origin, &name, &dir)?;
    prepare_out_dir(&opts.out)?;
    let meta = Meta::new(&plan, opts.shard);
    let rows = run_samples(&plan, meta.first, meta.end, opts.jobs, opts.keep, &opts.out, opts.quiet)?;
    let summary = write_outputs(&opts.out, &meta, &rows).map_err(Failure::Run)?;
    if !opts.quiet {
        print_summary(&meta, &summary, &opts.out, start.elapsed().as_secs_f64());
    }
    Ok(())
}

/// The few lines `sweep` and `sweep-merge` print.
pub fn print_summary(meta: &Meta, s: &Summary, out: &Path, secs: f64) {
    let part = if meta.shard == Shard::WHOLE { String::new() } else { format!(" (shard {})", meta.shard) };
    println!(
        "{}{part}: {} samples in {secs:.2} s: {} ok, {} diverged, {} invalid",
        meta.name, s.samples, s.ok, s.diverged, s.invalid
    );
    for l in &s.limits {
        println!("{}: {} of {} samples keep it ({:.1} %)", l.name, l.kept, s.samples, 100.0 * l.fraction);
        for (m, k) in &l.kept_per_metric {
            println!("  {m} <= {}: {k}", l.max);
        }
    }
    let what = if meta.shard == Shard::WHOLE { ", figures/, sweep.html" } else { "" };
    println!("wrote {}/samples.csv, summary.json, sweep.json{what}", out.display());
}
