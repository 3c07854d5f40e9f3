//! `hydroservo reproduce`: the paper's six scenarios in parallel, their
//! figures, the claims and the report.
//!
//! Scenario runs and figures are independent tasks on a rayon pool. Every
//! file goes through [`Staged`]: written under a temporary name, renamed
//! into place only when complete. `report.html` and `claims.json` come
//! last, so a directory with a report holds everything the report names.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, anyhow};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::claims::{self, ClaimsFile};
use crate::failure::Failure;
use crate::figures;
use crate::output::{Staged, prepare_out_dir, stage_run};
use crate::paper::SCENARIOS;
use crate::plot::Figure;
use crate::report::{self, FigureRef};
use crate::run::{self, RunOutput};
use crate::scenario::{Scenario, load_preset};

/// Options of `reproduce`.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output directory.
    pub out: PathBuf,
    /// Exit with 1 when a claim fails.
    pub check: bool,
    /// Worker threads; `None` for one per core.
    pub jobs: Option<usize>,
    /// No progress bar and no table.
    pub quiet: bool,
}

fn stage_figure(staged: &mut Staged, dir: &Path, stem: &str, fig: &Figure) -> anyhow::Result<()> {
    staged.write(&dir.join(format!("{stem}.png")), &fig.png()?)?;
    staged.write(&dir.join(format!("{stem}.svg")), fig.svg()?.as_bytes())?;
    Ok(())
}

/// Runs one scenario and writes its directory.
fn run_one(s: &Scenario, out: &Path) -> anyhow::Result<RunOutput> {
    let result = run::run(s).map_err(|e| anyhow!("scenario {}: {e}", s.name))?;
    let dir = out.join(&s.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut staged = Staged::default();
    stage_run(&mut staged, &dir, s, &result)?;
    stage_figure(&mut staged, &dir, "error", &figures::error_figure(s, &result))?;
    staged.commit()?;
    Ok(result)
}

/// The whole reproduction.
pub fn reproduce(opts: &Options) -> Result<(), Failure> {
    let start = Instant::now();
    prepare_out_dir(&opts.out)?;
    let mut scenarios = BTreeMap::new();
    for p in SCENARIOS {
        scenarios.insert(p.id.to_string(), load_preset(p.id)?);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.unwrap_or(0))
        .build()
        .map_err(|e| Failure::Run(anyhow!("cannot start the worker threads: {e}")))?;

    let bar = ProgressBar::new(SCENARIOS.len() as u64 + 1);
    if opts.quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{prefix:>10} [{bar:30}] {pos}/{len} {msg}")
            .map_err(|e| Failure::Run(e.into()))?
            .progress_chars("=> "),
    );
    bar.set_prefix("reproduce");

    let results: Vec<(String, anyhow::Result<RunOutput>)> = pool.install(|| {
        scenarios
            .par_iter()
            .map(|(id, s)| {
                let r = run_one(s, &opts.out);
                bar.inc(1);
                bar.set_message(id.clone());
                (id.clone(), r)
            })
            .collect()
    });
    let mut runs = BTreeMap::new();
    for (id, r) in results {
        runs.insert(id, r.map_err(Failure::Run)?);
    }

    let comparisons: Vec<(&str, &str, Figure)> = vec![
        (
            "compare-errors",
            "Tracking error of every controller, both cylinders (log scale)",
            figures::comparison_figure(&runs),
        ),
        (
            "aflsc-estimates",
            "AFLSC's adaptive estimates a^ in simulation (Fig. 6) and the laboratory (Fig. 7)",
            figures::estimates_figure(&runs),
        ),
        ("lab-valve", "Valve command u of the laboratory runs (Figs. 4 and 7)", figures::valve_figure(&runs)),
    ];
    let rendered: Vec<anyhow::Result<(Vec<u8>, String)>> =
        pool.install(|| comparisons.par_iter().map(|(_, _, f)| Ok((f.png()?, f.svg()?))).collect());
    bar.set_message("report");

    let claims = claims::evaluate(&runs).map_err(Failure::Run)?;
    let mut figure_refs: Vec<FigureRef> = SCENARIOS
        .iter()
        .map(|p| FigureRef {
            stem: format!("{}/error", p.id),
            caption: format!("{}: tracking error", scenarios[p.id].description),
        })
        .collect();
    let mut staged = Staged::default();
    let write_all = |staged: &mut Staged| -> anyhow::Result<()> {
        for ((stem, caption, _), r) in comparisons.iter().zip(rendered) {
            let (png, svg) = r?;
            staged.write(&opts.out.join(format!("{stem}.png")), &png)?;
            staged.write(&opts.out.join(format!("{stem}.svg")), svg.as_bytes())?;
            figure_refs.push(FigureRef { stem: stem.to_string(), caption: caption.to_string() });
        }
        let json = serde_json::to_string_pretty(&ClaimsFile { claims: claims.clone() })?;
        staged.write(&opts.out.join("claims.json"), format!("{json}\n").as_bytes())?;
        staged.write(
            &opts.out.join("report.html"),
            report::render(&scenarios, &runs, &claims, &figure_refs).as_bytes(),
        )?;
        Ok(())
    };
    write_all(&mut staged).map_err(Failure::Run)?;
    staged.commit().map_err(Failure::Run)?;
    bar.inc(1);
    bar.finish_and_clear();

    if !opts.quiet {
        print!("{}", claims::table(&claims));
        println!(
            "wrote {}/report.html, claims.json and one directory per scenario in {:.2} s",
            opts.out.display(),
            start.elapsed().as_secs_f64()
        );
    }
    if opts.check && claims.iter().any(|c| !c.pass) {
        return Err(Failure::Run(anyhow!("{} claim(s) failed", claims.iter().filter(|c| !c.pass).count())));
    }
    Ok(())
}
