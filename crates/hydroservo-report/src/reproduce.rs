//! `hydroservo reproduce`: the paper's scenarios (and those of the claims
//! beyond it) run in parallel, each run's files and figures written on the
//! worker that ran it, then the comparison and claim figures, `claims.json`
//! and `report.html`.
//!
//! Every file goes through [`Staged`]: written under a temporary name,
//! renamed into place only when complete. `report.html` and `claims.json`
//! come last, so a directory with a report holds everything the report
//! names.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Context;
use rayon::prelude::*;

use hydroservo_study::error::Error;
use hydroservo_study::paper::beyond;
use hydroservo_study::paper::runs::{CSV_RATE_HZ, claim_scenarios, evaluate_all, run_all, stage_run_files};
use hydroservo_study::paper::{CLAIM_WINDOWS, Claim, ClaimsFile};
use hydroservo_study::progress::Progress;
use hydroservo_study::run::RunOutput;
use hydroservo_study::scenario::Scenario;
use hydroservo_study::staging::{Staged, prepare_out_dir};
use hydroservo_study::table::Quantity;
use hydroservo_study::workers::pool;

use crate::figures;
use crate::html::{FigureRef, Links};
use crate::interactive;
use crate::plot::{Figure, Size};
use crate::reproduction::{self, Decimation, Provenance};
use crate::schematic;

/// What a reproduction is asked to do.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output directory.
    pub out: PathBuf,
    /// Worker threads; `None` for one per core.
    pub jobs: Option<usize>,
    /// Figures embedded in `report.html`, which then needs no other file.
    pub single_file: bool,
}

/// A figure rendered three ways: drawn once to SVG at each size, each PNG
/// rasterised from its size's SVG; the desktop SVG is the one linked.
struct Rendered {
    desktop: Vec<u8>,
    phone: Vec<u8>,
    svg: String,
    /// CSS sizes of the desktop and phone PNGs \[px\].
    css: [(u32, u32); 2],
}

impl Rendered {
    fn of(fig: &Figure) -> anyhow::Result<Self> {
        let (desktop, phone) = rayon::join(|| fig.drawn(Size::Desktop), || fig.drawn(Size::Phone));
        let (desktop, phone) = (desktop?, phone?);
        Ok(Rendered { css: [desktop.css, phone.css], desktop: desktop.png, phone: phone.png, svg: desktop.svg })
    }

    fn stage(&self, staged: &mut Staged, out: &Path, stem: &str) -> anyhow::Result<()> {
        staged.write(&out.join(format!("{stem}.png")), &self.desktop)?;
        staged.write(&out.join(format!("{stem}.phone.png")), &self.phone)?;
        staged.write(&out.join(format!("{stem}.svg")), self.svg.as_bytes())
    }

    fn reference(&self, stem: &str, caption: &str) -> FigureRef {
        FigureRef { stem: stem.to_string(), caption: caption.to_string(), desktop: self.css[0], phone: self.css[1] }
    }
}

/// A finished scenario: its run, its figures, and the rows its CSV holds.
struct Done {
    run: RunOutput,
    figures: Vec<(FigureRef, Rendered)>,
    rows: usize,
}

/// Writes one finished run's directory; a run beyond the paper gets its
/// files but no figures of its own (the report compares it instead).
fn write_run(s: &Scenario, result: RunOutput, out: &Path) -> anyhow::Result<Done> {
    let dir = out.join(&s.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut staged = Staged::default();
    let rows = stage_run_files(&mut staged, &dir, s, &result)?;
    if beyond::SCENARIOS.contains(&s.name.as_str()) {
        staged.commit()?;
        return Ok(Done { rows, run: result, figures: Vec::new() });
    }
    let lab = result.table.axis(Quantity::MeasuredPosition, 0).is_some();
    let specs: [(&str, String, Figure); 4] = [
        (
            "error",
            if lab { "tracking error, true and measured" } else { "tracking error" }.to_string(),
            figures::run::error_figure(s, &result),
        ),
        ("position", "piston position and reference".into(), figures::run::position_figure(s, &result)),
        ("pressure", "chamber pressures, supply and cavitation".into(), figures::run::pressure_figure(s, &result)),
        ("command", "valve command and saturation".into(), figures::run::command_figure(s, &result)),
    ];
    // The interactive chart's data, read by the report when its box opens.
    let chart = figures::run_chart::run_chart(s, &result);
    staged.write(&dir.join("chart.js"), interactive::chart_file(&s.name, &chart).as_bytes())?;
    let rendered: Vec<anyhow::Result<Rendered>> = specs.par_iter().map(|(_, _, fig)| Rendered::of(fig)).collect();
    let mut figs = Vec::new();
    for ((name, caption, _), r) in specs.into_iter().zip(rendered) {
        let r = r?;
        r.stage(&mut staged, &dir, name)?;
        figs.push((r.reference(&format!("{}/{name}", s.name), &format!("{}: {caption}", s.description)), r));
    }
    staged.commit()?;
    Ok(Done { rows, run: result, figures: figs })
}

/// The whole reproduction into `opts.out`; returns every claim, the
/// paper's first, then those beyond it.
pub fn reproduce(opts: &Options, progress: &dyn Progress) -> Result<Vec<Claim>, Error> {
    let _lock = prepare_out_dir(&opts.out)?;
    // Two `git` processes read the source tree's commit: started now, they
    // finish beside the runs instead of after the last figure.
    let provenance = std::thread::spawn(Provenance::collect);
    let scenarios = claim_scenarios()?;
    progress.start(scenarios.len() as u64 + 1, "reproduce");
    let done = run_all(&scenarios, opts.jobs, progress, |s, run| write_run(s, run, &opts.out))?;
    let mut runs = BTreeMap::new();
    let mut run_figures = BTreeMap::new();
    let mut images = BTreeMap::new();
    let mut decimation = Decimation { rate_hz: CSV_RATE_HZ, rows: BTreeMap::new() };
    for (id, done) in done {
        decimation.rows.insert(id.clone(), (done.rows, done.run.metrics.samples));
        let mut refs = Vec::new();
        for (f, rendered) in done.figures {
            images.insert(f.stem.clone(), (rendered.desktop, rendered.phone));
            refs.push(f);
        }
        run_figures.insert(id.clone(), refs);
        runs.insert(id, done.run);
    }
    progress.message("figures");
    let all = evaluate_all(&runs).map_err(Error::Run)?;
    let (claims, beyond_claims): (Vec<Claim>, Vec<Claim>) = all.iter().cloned().partition(|c| !c.beyond_the_paper);
    let mut figures = comparison_and_claim_figures(&runs, &claims);
    figures.push((
        "beyond-kalman".into(),
        "Beyond the paper: AFLSC in the laboratory with the paper's Butterworth chain and with a Kalman estimator (true error, log scale)".into(),
        figures::beyond::figure(&runs),
    ));
    let pool = pool(opts.jobs)?;
    let rendered: Vec<anyhow::Result<Rendered>> =
        pool.install(|| figures.par_iter().map(|(_, _, f)| Rendered::of(f)).collect());
    progress.message("report");

    let mut staged = Staged::default();
    let write_all = |staged: &mut Staged| -> anyhow::Result<()> {
        let (mut comparisons, mut claim_figures) = (Vec::new(), BTreeMap::new());
        for ((stem, caption, _), r) in figures.iter().zip(rendered) {
            let r = r?;
            r.stage(staged, &opts.out, stem)?;
            let f = r.reference(stem, caption);
            images.insert(stem.clone(), (r.desktop, r.phone));
            match CLAIM_WINDOWS.iter().find(|c| figures::claims::stem(c.id) == *stem) {
                Some(c) => {
                    claim_figures.insert(c.id.to_string(), f);
                }
                None => comparisons.push(f),
            }
        }
        let json = serde_json::to_string_pretty(&ClaimsFile { claims: all.clone() })?;
        staged.write(&opts.out.join("claims.json"), format!("{json}\n").as_bytes())?;
        let robot_svg = scenarios
            .get("fig3-flsc-sim")
            .and_then(|s| s.plant.robot())
            .map(|r| schematic::robot_svg(&r.mechanism, hydroservo::plant::Plant::strokes(r)));
        let provenance = provenance.join().unwrap_or_else(|_| Provenance::collect());
        let links = if opts.single_file { Links::SingleFile(std::mem::take(&mut images)) } else { Links::Files };
        let html = reproduction::render(&reproduction::Inputs {
            scenarios: &scenarios,
            runs: &runs,
            claims: &claims,
            beyond: &beyond_claims,
            run_figures: &run_figures,
            claim_figures: &claim_figures,
            comparisons: &comparisons,
            links: &links,
            decimation: &decimation,
            provenance: &provenance,
            robot_svg: robot_svg.as_deref().unwrap_or(""),
            block_svg: &schematic::aflsc_block_svg(),
        });
        staged.write(&opts.out.join("report.html"), html.as_bytes())?;
        Ok(())
    };
    write_all(&mut staged).map_err(Error::Run)?;
    staged.commit().map_err(Error::Run)?;
    progress.advance();
    progress.finish();
    Ok(all)
}

/// The figures across runs and one zoom per claim: `(stem, caption, figure)`.
fn comparison_and_claim_figures(runs: &BTreeMap<String, RunOutput>, claims: &[Claim]) -> Vec<(String, String, Figure)> {
    let mut v = vec![
        (
            "compare-errors".to_string(),
            "Tracking error of every controller, both cylinders (log scale)".to_string(),
            figures::run::comparison_figure(runs),
        ),
        (
            "aflsc-estimates".into(),
            "AFLSC's adaptive estimates â in simulation (Fig. 6) and the laboratory (Fig. 7)".into(),
            figures::run::estimates_figure(runs),
        ),
        (
            "lab-valve".into(),
            "Valve command u of the laboratory runs (Figs. 4 and 7)".into(),
            figures::run::valve_figure(runs),
        ),
    ];
    for cw in &CLAIM_WINDOWS {
        if let Some(run) = runs.get(cw.scenario) {
            let reference = cw.reference.and_then(|r| runs.get(r));
            let figure = figures::claims::claim_figure(cw, claims, run, reference);
            v.push((figures::claims::stem(cw.id), figures::claims::caption(cw), figure));
        }
    }
    v
}
