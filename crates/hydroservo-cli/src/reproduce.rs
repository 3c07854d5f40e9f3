//! `hydroservo reproduce`: the paper's six scenarios in parallel, their
//! figures, the claims and the report.
//!
//! Scenario runs and figures are independent tasks on a rayon pool. Every
//! file goes through [`Staged`]: written under a temporary name, renamed
//! into place only when complete. `report.html` and `claims.json` come
//! last, so a directory with a report holds everything the report names.
//! Each run's `trajectory.csv` keeps every k-th sample (about
//! [`CSV_RATE_HZ`]): metrics, claims and figures use every sample, in memory.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, anyhow};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::beyond;
use crate::claims::{self, Claim, ClaimsFile};
use crate::evidence;
use crate::failure::Failure;
use crate::figures;
use crate::output::{Staged, prepare_out_dir, stage_run};
use crate::paper::{CLAIM_WINDOWS, SCENARIOS};
use crate::plot::{Figure, Size};
use crate::report::provenance::Provenance;
use crate::report::{self, Decimation, FigureRef, Links};
use crate::run::{self, RunOutput};
use crate::scenario::{Scenario, load_preset};
use crate::schematic;
use crate::table::{Column, Table};

/// Rate of the rows `reproduce` writes to each `trajectory.csv` [Hz]:
/// above twice the 80 Hz laboratory limit cycle, and small enough that the
/// whole output stays well under 20 MB.
pub const CSV_RATE_HZ: f64 = 200.0;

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
    /// Figures embedded in `report.html`, which then needs no other file.
    pub single_file: bool,
}

/// A figure rendered three ways.
struct Rendered {
    desktop: Vec<u8>,
    phone: Vec<u8>,
    svg: String,
}

fn png_size(png: &[u8]) -> (u32, u32) {
    let be = |i: usize| png.get(i..i + 4).map_or(0, |b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]));
    (be(16), be(20))
}

impl Rendered {
    fn of(fig: &Figure) -> anyhow::Result<Self> {
        Ok(Rendered { desktop: fig.png_at(Size::Desktop)?, phone: fig.png_at(Size::Phone)?, svg: fig.svg()? })
    }

    fn stage(&self, staged: &mut Staged, out: &Path, stem: &str) -> anyhow::Result<()> {
        staged.write(&out.join(format!("{stem}.png")), &self.desktop)?;
        staged.write(&out.join(format!("{stem}.phone.png")), &self.phone)?;
        staged.write(&out.join(format!("{stem}.svg")), self.svg.as_bytes())
    }

    fn reference(&self, stem: &str, caption: &str) -> FigureRef {
        FigureRef {
            stem: stem.to_string(),
            caption: caption.to_string(),
            desktop: png_size(&self.desktop),
            phone: png_size(&self.phone),
        }
    }
}

/// Every `every`-th row of `table`, from the first.
pub fn decimate(table: &Table, every: usize) -> Table {
    let every = every.max(1);
    Table {
        columns: table
            .columns
            .iter()
            .map(|c| Column { values: c.values.iter().copied().step_by(every).collect(), ..c.clone() })
            .collect(),
    }
}

/// Rows to skip for [`CSV_RATE_HZ`] at `sample_rate`.
pub fn csv_stride(sample_rate: f64) -> usize {
    (sample_rate / CSV_RATE_HZ).round().max(1.0) as usize
}

/// A finished scenario: its run, its figures, and the rows its CSV holds.
struct Done {
    run: RunOutput,
    figures: Vec<(FigureRef, Rendered)>,
    rows: usize,
}

/// Rows of `trajectory.csv` at most for a run beyond the paper, which has
/// no figures of its own: the 60 s run would otherwise write 12,000.
const BEYOND_ROWS: usize = 600;

/// Runs one scenario and writes its directory; a run beyond the paper gets
/// its files but no figures of its own (the report compares it instead).
fn run_one(s: &Scenario, out: &Path) -> anyhow::Result<Done> {
    let result = run::run(s).map_err(|e| anyhow!("scenario {}: {e}", s.name))?;
    let dir = out.join(&s.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut staged = Staged::default();
    let beyond = beyond::SCENARIOS.contains(&s.name.as_str());
    let mut stride = csv_stride(s.config.sample_rate);
    if beyond {
        stride = stride.max(result.table.rows().div_ceil(BEYOND_ROWS));
    }
    let thin = RunOutput { table: decimate(&result.table, stride), ..result.clone() };
    stage_run(&mut staged, &dir, s, &thin)?;
    if beyond {
        staged.commit()?;
        return Ok(Done { rows: thin.table.rows(), run: result, figures: Vec::new() });
    }
    let lab = result.table.axis(crate::table::Quantity::MeasuredPosition, 0).is_some();
    let specs: [(&str, String, Figure); 4] = [
        (
            "error",
            if lab { "tracking error, true and measured" } else { "tracking error" }.to_string(),
            figures::error_figure(s, &result),
        ),
        ("position", "piston position and reference".into(), figures::position_figure(s, &result)),
        ("pressure", "chamber pressures, supply and cavitation".into(), figures::pressure_figure(s, &result)),
        ("command", "valve command and saturation".into(), figures::command_figure(s, &result)),
    ];
    let mut figs = Vec::new();
    for (name, caption, fig) in specs {
        let r = Rendered::of(&fig)?;
        r.stage(&mut staged, &dir, name)?;
        figs.push((r.reference(&format!("{}/{name}", s.name), &format!("{}: {caption}", s.description)), r));
    }
    staged.commit()?;
    Ok(Done { rows: thin.table.rows(), run: result, figures: figs })
}

/// The whole reproduction.
pub fn reproduce(opts: &Options) -> Result<(), Failure> {
    let start = Instant::now();
    prepare_out_dir(&opts.out)?;
    let mut scenarios = BTreeMap::new();
    for id in SCENARIOS.iter().map(|p| p.id).chain(beyond::SCENARIOS) {
        scenarios.insert(id.to_string(), load_preset(id)?);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.unwrap_or(0))
        .build()
        .map_err(|e| Failure::Run(anyhow!("cannot start the worker threads: {e}")))?;

    let bar = ProgressBar::new(scenarios.len() as u64 + 1);
    if opts.quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{prefix:>10} [{bar:30}] {pos}/{len} {msg}")
            .map_err(|e| Failure::Run(e.into()))?
            .progress_chars("=> "),
    );
    bar.set_prefix("reproduce");

    let results: Vec<(String, anyhow::Result<Done>)> = pool.install(|| {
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
    let mut run_figures = BTreeMap::new();
    let mut images = BTreeMap::new();
    let mut decimation = Decimation { rate_hz: CSV_RATE_HZ, rows: BTreeMap::new() };
    for (id, r) in results {
        let done = r.map_err(Failure::Run)?;
        decimation.rows.insert(id.clone(), (done.rows, done.run.metrics.samples));
        let mut refs = Vec::new();
        for (f, rendered) in done.figures {
            images.insert(f.stem.clone(), (rendered.desktop, rendered.phone));
            refs.push(f);
        }
        run_figures.insert(id.clone(), refs);
        runs.insert(id, done.run);
    }
    bar.set_message("figures");
    let claims = claims::evaluate(&runs).map_err(Failure::Run)?;
    let beyond_claims = beyond::evaluate(&runs).map_err(Failure::Run)?;
    let mut figures = comparison_and_claim_figures(&runs, &claims);
    figures.push((
        "beyond-kalman".into(),
        "Beyond the paper: AFLSC in the laboratory with the paper's Butterworth chain and with a Kalman estimator (true error, log scale)".into(),
        beyond::figure(&runs),
    ));
    let rendered: Vec<anyhow::Result<Rendered>> =
        pool.install(|| figures.par_iter().map(|(_, _, f)| Rendered::of(f)).collect());
    bar.set_message("report");

    let mut staged = Staged::default();
    let write_all = |staged: &mut Staged| -> anyhow::Result<()> {
        let (mut comparisons, mut claim_figures) = (Vec::new(), BTreeMap::new());
        for ((stem, caption, _), r) in figures.iter().zip(rendered) {
            let r = r?;
            r.stage(staged, &opts.out, stem)?;
            let f = r.reference(stem, caption);
            images.insert(stem.clone(), (r.desktop, r.phone));
            match CLAIM_WINDOWS.iter().find(|c| evidence::stem(c.id) == *stem) {
                Some(c) => {
                    claim_figures.insert(c.id.to_string(), f);
                }
                None => comparisons.push(f),
            }
        }
        let all: Vec<Claim> = claims.iter().chain(&beyond_claims).cloned().collect();
        let json = serde_json::to_string_pretty(&ClaimsFile { claims: all })?;
        staged.write(&opts.out.join("claims.json"), format!("{json}\n").as_bytes())?;
        let robot_svg = scenarios.get("fig3-flsc-sim").and_then(|s| s.plant.robot()).map(schematic::robot_svg);
        let links = if opts.single_file { Links::SingleFile(std::mem::take(&mut images)) } else { Links::Files };
        let html = report::render(&report::Inputs {
            scenarios: &scenarios,
            runs: &runs,
            claims: &claims,
            beyond: &beyond_claims,
            run_figures: &run_figures,
            claim_figures: &claim_figures,
            comparisons: &comparisons,
            links: &links,
            decimation: &decimation,
            provenance: &Provenance::collect(),
            robot_svg: robot_svg.as_deref().unwrap_or(""),
            block_svg: &schematic::aflsc_block_svg(),
        });
        staged.write(&opts.out.join("report.html"), html.as_bytes())?;
        Ok(())
    };
    write_all(&mut staged).map_err(Failure::Run)?;
    staged.commit().map_err(Failure::Run)?;
    bar.inc(1);
    bar.finish_and_clear();

    if !opts.quiet {
        print!("{}", claims::table(&claims));
        print!("{}", claims::table(&beyond_claims).replace("claims hold", "claims beyond the paper hold"));
        println!(
            "wrote {}/report.html, claims.json and one directory per scenario in {:.2} s",
            opts.out.display(),
            start.elapsed().as_secs_f64()
        );
    }
    let failed = claims.iter().chain(&beyond_claims).filter(|c| !c.pass).count();
    if opts.check && failed > 0 {
        return Err(Failure::Run(anyhow!("{failed} claim(s) failed")));
    }
    Ok(())
}

/// The figures across runs and one zoom per claim: `(stem, caption, figure)`.
fn comparison_and_claim_figures(runs: &BTreeMap<String, RunOutput>, claims: &[Claim]) -> Vec<(String, String, Figure)> {
    let mut v = vec![
        (
            "compare-errors".to_string(),
            "Tracking error of every controller, both cylinders (log scale)".to_string(),
            figures::comparison_figure(runs),
        ),
        (
            "aflsc-estimates".into(),
            "AFLSC's adaptive estimates â in simulation (Fig. 6) and the laboratory (Fig. 7)".into(),
            figures::estimates_figure(runs),
        ),
        (
            "lab-valve".into(),
            "Valve command u of the laboratory runs (Figs. 4 and 7)".into(),
            figures::valve_figure(runs),
        ),
    ];
    for cw in &CLAIM_WINDOWS {
        if let Some(run) = runs.get(cw.scenario) {
            let caption =
                format!("Claim {}: the error over its window, the threshold band and the measured statistic", cw.id);
            v.push((evidence::stem(cw.id), caption, evidence::claim_figure(cw, claims, run)));
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Quantity;

    #[test]
    fn decimation_keeps_every_kth_row_from_the_first() {
        let mut t = Table::default();
        t.push(Quantity::Time, None, (0..=10).map(f64::from).collect());
        t.push(Quantity::Error, Some(0), (0..=10).map(|k| f64::from(k) * 2.0).collect());
        let d = decimate(&t, 5);
        assert_eq!(d.time(), &[0.0, 5.0, 10.0]);
        assert_eq!(d.axis(Quantity::Error, 0).unwrap(), &[0.0, 10.0, 20.0]);
        assert_eq!(d.columns[1].name, "e1");
        assert_eq!(csv_stride(5000.0), 25);
        assert_eq!(csv_stride(1000.0), 5);
        assert_eq!(csv_stride(100.0), 1);
    }
}
