//! Arguments and commands: parse, dispatch, exit code.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::anyhow;
use clap::{Parser, Subcommand};

use crate::analyze;
use crate::failure::Failure;
use crate::output::{clean_up_on_signals, prepare_out_dir, run_into};
use crate::presets;
use crate::reproduce;
use crate::run::{self, Metrics};
use crate::scenario::{self, InputError, Scenario};
use crate::sweep;

/// Electro-hydraulic servo simulation and feedback-linearisation control.
#[derive(Debug, Parser)]
#[command(name = "hydroservo", version, about)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one scenario and write trajectory.csv, metrics.json and scenario.toml.
    Run {
        /// Scenario file (TOML).
        file: Option<PathBuf>,
        /// Run a built-in scenario instead of a file (see `list`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// Rerun every figure of the paper and check its claims: per-scenario
    /// outputs and figures, comparison figures, claims.json and report.html.
    Reproduce {
        /// Output directory, created if missing.
        #[arg(long, default_value = "reproduce-out")]
        out: PathBuf,
        /// Exit with code 1 when any claim fails.
        #[arg(long)]
        check: bool,
        /// Worker threads (default: one per core).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        jobs: Option<u64>,
        /// No progress bar, no table.
        #[arg(long)]
        quiet: bool,
        /// Embed the figures in report.html, so that it works alone.
        #[arg(long)]
        single_file: bool,
    },
    /// Monte-Carlo and grid studies of a scenario: samples.csv, summary.json,
    /// figures and sweep.html.
    Sweep {
        /// Sweep file (TOML).
        file: Option<PathBuf>,
        /// Run a built-in sweep instead of a file (`fig7-robustness`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "sweep-out")]
        out: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        jobs: Option<u64>,
        /// Run only part I of N (0 <= I < N); `sweep-merge` joins the parts.
        #[arg(long, value_parser = sweep::results::Shard::parse, default_value = "0/1")]
        shard: sweep::results::Shard,
        /// Samples whose files go to samples/NNNNNN/.
        #[arg(long, value_enum, default_value = "none")]
        keep_trajectories: sweep::sample::Keep,
        /// No progress bar, no summary.
        #[arg(long)]
        quiet: bool,
    },
    /// Merge the directories of `sweep --shard 0/N` ... `N-1/N` into one sweep.
    SweepMerge {
        /// The shard directories, each once.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "sweep-out")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// The scenario's plant linearised across the stroke: hydraulic modes,
    /// frequency responses, margins; analysis.json, figures, analysis.html.
    Analyze {
        /// Scenario file (TOML).
        file: Option<PathBuf>,
        /// Analyse a built-in scenario instead of a file (see `list`).
        #[arg(long, conflicts_with = "file")]
        preset: Option<String>,
        /// Operating points across the stroke besides mid stroke (5 % to 95 %).
        #[arg(long, default_value = "9", value_parser = clap::value_parser!(u64).range(1..=1000))]
        positions: u64,
        /// Analyse at these piston positions instead [m], one per axis, comma-separated.
        #[arg(long, value_delimiter = ',', conflicts_with = "positions")]
        at: Option<Vec<f64>>,
        /// Output directory, created if missing.
        #[arg(long, default_value = "analyze-out")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// List the built-in scenarios.
    List,
    /// Print a built-in scenario's TOML (a starting point for your own).
    Show {
        /// Preset name (see `list`).
        name: String,
    },
}

/// Parses the arguments, runs the command, maps failures to exit codes.
pub fn main() -> ExitCode {
    clean_up_on_signals();
    match dispatch(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}

fn dispatch(args: Args) -> Result<(), Failure> {
    match args.command {
        Command::List => {
            for (name, text) in presets::PRESETS {
                println!("{name:<16} {}", scenario::description(text, name)?);
            }
            Ok(())
        }
        Command::Show { name } => {
            let text = presets::get(&name).ok_or_else(|| {
                InputError::Message(format!("no preset named {name:?} (presets: {})", presets::names()))
            })?;
            print!("{text}");
            Ok(())
        }
        Command::Reproduce { out, check, jobs, quiet, single_file } => {
            reproduce::reproduce(&reproduce::Options { out, check, jobs: jobs.map(|j| j as usize), quiet, single_file })
        }
        Command::Sweep { file, preset, out, jobs, shard, keep_trajectories, quiet } => sweep::sweep(&sweep::Options {
            file,
            preset,
            out,
            jobs: jobs.map(|j| j as usize),
            shard,
            keep: keep_trajectories,
            quiet,
        }),
        Command::SweepMerge { shards, out, quiet } => sweep::merge::merge(&shards, &out, quiet),
        Command::Analyze { file, preset, positions, at, out, quiet } => {
            let scenario = scenario::load(file.as_deref(), preset.as_deref())?;
            let points = match at {
                Some(x) => analyze::Points::At(analyze::check_positions(&scenario, &x)?),
                None => analyze::Points::Across(positions as usize),
            };
            let analysis = analyze::analyze(&scenario, &points).map_err(|e| match e {
                hydroservo::error::SimError::InvalidParameter { .. } => {
                    Failure::Input(anyhow!("scenario {}: {e}", scenario.name))
                }
                other => Failure::Run(anyhow!("scenario {}: {other}", scenario.name)),
            })?;
            prepare_out_dir(&out)?;
            let mut staged = crate::output::Staged::default();
            analyze::render::stage(&mut staged, &out, &analysis).map_err(Failure::Run)?;
            staged.commit().map_err(Failure::Run)?;
            if !quiet {
                print!("{}", analyze::render::summary(&analysis));
                println!("wrote {}/analysis.json, analysis.html and figures", out.display());
            }
            Ok(())
        }
        Command::Run { file, preset, out, quiet } => {
            let scenario = scenario::load(file.as_deref(), preset.as_deref())?;
            prepare_out_dir(&out)?;
            for w in &scenario.warnings {
                eprintln!("warning: {w}");
            }
            let (metrics, elapsed) =
                run_into(&out, &scenario).map_err(|e| Failure::Run(anyhow!("scenario {}: {e}", scenario.name)))?;
            for w in run::warnings(&scenario, &metrics) {
                eprintln!("warning: {w}");
            }
            if !quiet {
                print_summary(&scenario, &metrics, elapsed, &out);
            }
            Ok(())
        }
    }
}

fn fmt_mm(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x:.4}"))
}

fn print_summary(s: &Scenario, m: &Metrics, elapsed: Duration, out: &Path) {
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
    println!("{:<6} {:<12} {:<14} {:>12} {:>14}", "axis", "controller", "window", "RMS e [mm]", "max |e| [mm]");
    for w in &m.windows {
        for (i, a) in w.axes.iter().enumerate() {
            println!(
                "{:<6} {:<12} {:<14} {:>12} {:>14}",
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
