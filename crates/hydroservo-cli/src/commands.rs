//! Each command: its arguments into library calls, its results onto the
//! terminal.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::anyhow;

use hydroservo::error::SimError;
use hydroservo_report::sweep::Pages;
use hydroservo_report::{analysis as analysis_page, reproduce};
use hydroservo_study::analyze::{self, Points};
use hydroservo_study::codegen;
use hydroservo_study::paper::claims;
use hydroservo_study::run::{self, Metrics, run_into};
use hydroservo_study::scenario::{self, Scenario};
use hydroservo_study::staging::{Staged, prepare_out_dir};
use hydroservo_study::sweep::results::{Meta, Shard, Summary};
use hydroservo_study::sweep::{self, merge::merge};
use hydroservo_study::{Error, presets};

use crate::args::Command;
use crate::progress::Bar;

/// Runs `command`.
pub fn dispatch(command: Command) -> Result<(), Error> {
    match command {
        Command::List => {
            for (name, text) in presets::PRESETS {
                println!("{name:<16} {}", scenario::description(text, name)?);
            }
            // After a blank line, so that a reader of the scenarios' names
            // (the first word of each line) stops before the sweeps.
            println!("\nBuilt-in sweeps (hydroservo sweep --preset NAME):");
            for (name, text) in sweep::presets::SWEEPS {
                let spec = sweep::spec::parse(text, &format!("sweep {name}"), name, Path::new("."))?;
                println!("{name:<16} {}", spec.description);
            }
            Ok(())
        }
        Command::Identify(a) => crate::identify::identify(&a),
        Command::ScenarioReference => {
            print!("{}", scenario::reference_page::markdown());
            Ok(())
        }
        Command::Show { name } => {
            print!("{}", hydroservo_study::sweep::presets::show(&name)?);
            Ok(())
        }
        Command::Reproduce { out, check, jobs, quiet, single_file } => {
            let start = Instant::now();
            let opts = reproduce::Options { out: out.clone(), jobs: jobs.map(|j| j as usize), single_file };
            let all = reproduce::reproduce(&opts, &Bar::new(quiet))?;
            if !quiet {
                let (paper, beyond): (Vec<_>, Vec<_>) = all.iter().cloned().partition(|c| !c.beyond_the_paper);
                print!("{}", claims::table(&paper));
                print!("{}", claims::table(&beyond).replace("claims hold", "claims beyond the paper hold"));
                println!(
                    "wrote {}/report.html, claims.json and one directory per scenario in {:.2} s",
                    out.display(),
                    start.elapsed().as_secs_f64()
                );
            }
            let failed = all.iter().filter(|c| !c.pass).count();
            if check && failed > 0 {
                return Err(Error::Run(anyhow!("{failed} claim(s) failed")));
            }
            Ok(())
        }
        Command::Sweep { file, preset, out, sample: Some(sample), quiet, .. } => {
            let one = sweep::one::OneSample { file, preset, sample, out: out.clone() };
            let (scenario, metrics, elapsed) = sweep::one::run_one(&one)?;
            if !quiet {
                print_run(&scenario, &metrics, elapsed, &out);
            }
            Ok(())
        }
        Command::Sweep { file, preset, out, jobs, shard, keep_trajectories, quiet, sample: None } => {
            let start = Instant::now();
            let opts = sweep::Options {
                file,
                preset,
                text: None,
                out: Some(out.clone()),
                jobs: jobs.map(|j| j as usize),
                shard,
                keep: keep_trajectories.into(),
            };
            let done = sweep::sweep(&opts, &Bar::new(quiet), &Pages)?;
            if !quiet {
                print_sweep(&done.meta, &done.summary, &out, start.elapsed().as_secs_f64());
            }
            none_ran(&done.summary, &out)
        }
        Command::SweepMerge { shards, out, quiet } => {
            let start = Instant::now();
            let (meta, summary) = merge(&shards, &out, &Pages)?;
            if !quiet {
                print_sweep(&meta, &summary, &out, start.elapsed().as_secs_f64());
            }
            none_ran(&summary, &out)
        }
        Command::Integrator { file, preset, position_um, pressure_bar } => {
            crate::integrator::report(file, preset, position_um, pressure_bar)
        }
        Command::Fmu { file, preset, out, fmi, part, quiet } => {
            crate::fmu::export(file, preset, &out, &fmi, &part, quiet)
        }
        Command::Codegen { file, preset, out, quiet } => {
            let scenario = scenario::load(file.as_deref(), preset.as_deref())?;
            let origin = match (&file, &preset) {
                (Some(f), _) => format!("file {}", f.display()),
                (None, Some(p)) => format!("preset {p}"),
                (None, None) => "no file".to_string(),
            };
            let written = codegen::write(&scenario, &origin, &out)?;
            if !quiet {
                println!("wrote {} in {}", written.join(", "), out.display());
                println!("build: make -C {} LIB=$PWD/target/release/libhydroservo_control.a", out.display());
            }
            Ok(())
        }
        Command::Analyze { file, preset, positions, at, out, quiet } => {
            let scenario = scenario::load(file.as_deref(), preset.as_deref())?;
            let points = match at {
                Some(x) => Points::At(analyze::check_positions(&scenario, &x)?),
                None => Points::Across(positions as usize),
            };
            let analysis = analyze::analyze(&scenario, &points).map_err(|e| match e {
                SimError::InvalidParameter { .. } => Error::Input(anyhow!("scenario {}: {e}", scenario.name)),
                other => Error::Run(anyhow!("scenario {}: {other}", scenario.name)),
            })?;
            let _lock = prepare_out_dir(&out)?;
            let mut staged = Staged::default();
            analysis_page::stage(&mut staged, &out, &analysis).map_err(Error::Run)?;
            staged.commit().map_err(Error::Run)?;
            if !quiet {
                print!("{}", analysis_page::summary(&analysis));
                println!("wrote {}/analysis.json, analysis.html and figures", out.display());
            }
            Ok(())
        }
        Command::Run { file, preset, out, quiet } => {
            let scenario = scenario::load(file.as_deref(), preset.as_deref())?;
            let _lock = prepare_out_dir(&out)?;
            for w in &scenario.warnings {
                eprintln!("warning: {w}");
            }
            // The loops' checks across the stroke, as analyze makes them (ten
            // operating points, 4000 frequencies each: 20 ms for a PID axis,
            // as long as a 30 s run). They run on the second core beside the
            // simulation and are said as soon as they are known, so a loop
            // the linearisation calls unstable is still said early in a long
            // run, and always before its summary.
            let (result, ()) = std::thread::scope(|scope| {
                let checks = scope.spawn(|| match analyze::loop_findings(&scenario) {
                    Ok(findings) => {
                        for f in findings {
                            eprintln!("{}: {}", f.level, f.message);
                        }
                    }
                    Err(e) => eprintln!("warning: the loops were not checked: {e}"),
                });
                let result = run_into(&out, &scenario);
                (result, checks.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            });
            let (metrics, elapsed) = result.map_err(|e| Error::Run(anyhow!("scenario {}: {e}", scenario.name)))?;
            for w in run::warnings(&scenario, &metrics) {
                eprintln!("warning: {w}");
            }
            if !quiet {
                print_run(&scenario, &metrics, elapsed, &out);
            }
            Ok(())
        }
    }
}

/// A sweep none of whose samples ran to the end fails (exit 1), its files
/// written: a job scheduler's `afterok` then sees that nothing came of it.
fn none_ran(summary: &hydroservo_study::sweep::results::Summary, out: &std::path::Path) -> Result<(), Error> {
    match sweep::none_ran(summary, Some(out)) {
        Some(message) => Err(Error::Run(anyhow!(message))),
        None => Ok(()),
    }
}

fn fmt_mm(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.4}"))
}

fn print_run(s: &Scenario, m: &Metrics, elapsed: Duration, out: &Path) {
    let secs = elapsed.as_secs_f64();
    println!(
        "{}: {} samples, {:.1} s simulated and written in {:.1} ms ({:.0}x real time), {} right-hand sides",
        s.name,
        m.samples,
        s.config.duration,
        secs * 1e3,
        s.config.duration / secs.max(1e-12),
        m.rhs_evaluations
    );
    // The columns as wide as their longest entry (axis and window names are the file's).
    let axis_w = m.axes.iter().map(|a| a.axis.len()).chain([6]).max().unwrap_or(6);
    let window_w = m.windows.iter().map(|w| w.name.len()).chain([14]).max().unwrap_or(14);
    println!(
        "{:<axis_w$} {:<12} {:<window_w$} {:>12} {:>14}",
        "axis", "controller", "window", "RMS e [mm]", "max |e| [mm]"
    );
    for w in &m.windows {
        for (i, a) in w.axes.iter().enumerate() {
            println!(
                "{:<axis_w$} {:<12} {:<window_w$} {:>12} {:>14}",
                a.axis,
                m.axes[i].controller,
                w.name,
                fmt_mm(a.rms_mm),
                fmt_mm(a.max_abs_mm)
            );
        }
    }
    println!("wrote {}/trajectory.csv, metrics.json, scenario.toml", out.display());
}

/// The few lines `sweep` and `sweep-merge` print.
fn print_sweep(meta: &Meta, s: &Summary, out: &Path, secs: f64) {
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
